# A sharded campaign as a Kubernetes Indexed Job (README, "Campaigns and studies past one
# machine"). Not run on this project's machine (no cluster here); written to the documented
# batch/v1 Job API. Every pod flies the shard JOB_COMPLETION_INDEX (`--shard auto/N`) and
# writes its records to a shared volume; when the Job completes, merge them:
#
#   kubectl apply -f scripts/recipes/k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete job/parafoil-campaign
#   parafoil merge /shared/records/*.json > campaign.txt   # on anything that mounts the volume
#
# The image needs the `parafoil` binary; the ConfigMap `parafoil-scenario` holds scenario.json;
# the PersistentVolumeClaim `parafoil-records` is ReadWriteMany. completions = the N of auto/N.
apiVersion: batch/v1
kind: Job
metadata:
  name: parafoil-campaign
spec:
  completionMode: Indexed
  completions: 64
  parallelism: 64
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: parafoil:latest
          command: ["/bin/sh", "-c"]
          args:
            - >-
              mkdir -p /shared/records &&
              parafoil montecarlo /scenario/scenario.json --runs 64000 --threads 1
              --shard auto/64 --records /shared/records/$JOB_COMPLETION_INDEX.json
          resources:
            requests: { cpu: "1", memory: 256Mi }
          volumeMounts:
            - { name: scenario, mountPath: /scenario }
            - { name: records, mountPath: /shared }
      volumes:
        - name: scenario
          configMap: { name: parafoil-scenario }
        - name: records
          persistentVolumeClaim: { claimName: parafoil-records }
