use super::integration::SlopeTable;
use super::problem::MinEnergyProblem;
use super::settings::SHOOTING_INTERVALS_MAX;
use super::shooting::IntervalEnds;
use super::transcription::Transcription;

use super::*;
use crate::scenario::canopy::Preset;

/// Parafoil 1 at sea level from `start` with altitude `tau_f`: the problem, a solver and its
/// set-up.
fn p1_problem(
    start: (f64, f64, f64),
    tau_f: f64,
) -> (MinEnergyProblem, MinEnergySolver, super::Setup) {
    let perf = Preset::Parafoil1.canopy().performance(1.225);
    let problem = MinEnergyProblem { start, tau_f, perf };
    let mut solver = MinEnergySolver::new(perf);
    let setup = solver.prepare(&problem).unwrap();
    (problem, solver, setup)
}

#[test]
fn slope_table_matches_newton_inversion() {
    for p in Preset::ALL {
        let c = p.canopy();
        let perf = c.performance(1.0);
        let t = SlopeTable::new(&perf);
        for i in 0..=1000 {
            let kappa =
                perf.max_curvature() * (i as f64 / 1000.0) * if i % 2 == 0 { 1.0 } else { -1.0 };
            let exact = perf.slope_for_curvature(kappa);
            let (k, _) = t.eval(kappa);
            assert!(
                (k / exact - 1.0).abs() < 1e-9,
                "{p:?} κ {kappa}: {k} vs {exact}"
            );
        }
        // Derivative against a central difference of the exact k.
        let kappa = 0.6 * perf.max_curvature();
        let h = 1e-7 * perf.max_curvature();
        let fd =
            (perf.slope_for_curvature(kappa + h) - perf.slope_for_curvature(kappa - h)) / (2.0 * h);
        let (_, dk) = t.eval(kappa);
        assert!((dk - fd).abs() < 1e-5 * fd.abs().max(1e-9), "{dk} vs {fd}");
    }
}

#[test]
fn variational_jacobian_matches_finite_differences() {
    let (_, solver, setup) = p1_problem((-300.0, 200.0, 1.0), 500.0);
    let a = [0.1, 0.3, -0.2];
    let e = solver.integrate(&setup, &setup.coefficients(&a), setup.steps);
    let j = MinEnergySolver::jacobian(&setup, &e);
    for col in 0..3 {
        let h = 1e-6;
        let mut ap = a;
        ap[col] += h;
        let mut am = a;
        am[col] -= h;
        let ep = solver.integrate(&setup, &setup.coefficients(&ap), setup.steps);
        let em = solver.integrate(&setup, &setup.coefficients(&am), setup.steps);
        let rp = MinEnergySolver::residual(&setup, &ep, 0);
        let rm = MinEnergySolver::residual(&setup, &em, 0);
        for row in 0..3 {
            let fd = (rp[row] - rm[row]) / (2.0 * h);
            assert!(
                (j[row][col] - fd).abs() < 1e-4 * (1.0 + fd.abs()),
                "J[{row}][{col}] {} vs {fd}",
                j[row][col]
            );
        }
    }
}

/// The transcription's assembled gradients and Lagrangian Hessian against central
/// differences of its totals.
#[test]
fn transcription_derivatives_match_finite_differences() {
    let perf = Preset::Parafoil1.canopy().performance(1.225);
    let table = SlopeTable::new(&perf);
    let mut t = Transcription::default();
    let nseg = 12;
    t.resize(nseg);
    for (j, v) in t.psi.iter_mut().enumerate() {
        // Some segments above κ_max so the penalty is exercised too.
        *v = 0.3 + 0.9 * libm::sin(0.7 * j as f64) + 0.05 * (j * j) as f64;
    }
    let start = [-300.0, 150.0, t.psi[0]];
    let length = 240.0;
    for lambda in [
        [0.0, 0.0, 0.0],
        [0.002, 0.0, 0.0],
        [0.0, -0.001, 0.0],
        [0.0, 0.0, 0.003],
    ] {
        let (totals, beta) = t.assemble(&table, length, start, &lambda);
        let lagrangian = |t: &Transcription, psi: &[f64], len: f64| {
            let v = t.totals(&table, psi, len, start);
            v[0] + lambda[0] * v[1] + lambda[1] * v[2] + lambda[2] * v[3]
        };
        let base = t.psi.clone();
        let n = nseg - 1;
        let h = 1e-6;
        for k in 0..=n {
            let shifted = |delta: f64| {
                let mut psi = base.clone();
                let mut len = length;
                if k < n {
                    psi[k + 1] += delta;
                } else {
                    len += delta;
                }
                (psi, len)
            };
            let (pp, lp) = shifted(h);
            let (pm, lm) = shifted(-h);
            let vp = t.totals(&table, &pp, lp, start);
            let vm = t.totals(&table, &pm, lm, start);
            for q in 0..4 {
                let fd = (vp[q] - vm[q]) / (2.0 * h);
                let g = t.grads[q][k];
                assert!(
                    (g - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                    "∇{q}[{k}] {g} vs {fd}"
                );
            }
            // Second differences of the Lagrangian (a larger step: rounding): diagonal (and
            // L–L) entries.
            let h2 = 1e-4;
            let (pp, lp) = shifted(h2);
            let (pm, lm) = shifted(-h2);
            let d2 = (lagrangian(&t, &pp, lp) - 2.0 * lagrangian(&t, &base, length)
                + lagrangian(&t, &pm, lm))
                / (h2 * h2);
            let exact = if k < n { t.diag[k] } else { beta };
            assert!(
                (exact - d2).abs() < 2e-3 * (1.0 + d2.abs()),
                "λ {lambda:?}: H[{k}][{k}] {exact} vs {d2}"
            );
        }
        assert!(totals[0] > 0.0);
    }
}

/// The condensed and the dense multiple-shooting steps solve the same linear system.
#[test]
fn condensed_and_dense_shooting_steps_agree() {
    let (_, solver, setup) = p1_problem((-400.0, 250.0, 1.0), 450.0);
    let a = [0.1, 0.3, -0.2];
    let count = 5;
    let mut nodes = [[0.0; 3]; 5];
    // Nodes near (not on) the trajectory so the defects are non-zero.
    let c = setup.coefficients(&a);
    let mut state = setup.start;
    for j in 0..count {
        nodes[j] = [
            state[0] + 3.0 * j as f64,
            state[1] - 2.0 * j as f64,
            state[2] + 0.01,
        ];
        let steps = MinEnergySolver::interval_start(&setup, j + 1, count)
            - MinEnergySolver::interval_start(&setup, j, count);
        state = solver.integrate_interval(&setup, state, &c, steps).0;
    }
    nodes[0] = setup.start;
    let mut ends: IntervalEnds = (
        [[0.0; 3]; SHOOTING_INTERVALS_MAX],
        [[[0.0; 3]; 3]; SHOOTING_INTERVALS_MAX],
        [[[0.0; 3]; 3]; SHOOTING_INTERVALS_MAX],
    );
    let norm = solver.shoot_all(&setup, &a, 0, &nodes, &mut ends);
    assert!(norm > 1.0);
    let mut step_c = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
    let mut step_d = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
    let mut dense = Vec::new();
    let dc = MinEnergySolver::condensed_step(&setup, 0, &nodes, &ends, &mut step_c).unwrap();
    let dd =
        MinEnergySolver::dense_step(&setup, 0, &nodes, &ends, &mut step_d, &mut dense).unwrap();
    for q in 0..3 {
        assert!(
            (dc[q] - dd[q]).abs() < 1e-8 * (1.0 + dc[q].abs()),
            "{dc:?} {dd:?}"
        );
    }
    for j in 0..count {
        for r in 0..3 {
            let (x, y) = (step_c[j][r], step_d[j][r]);
            assert!(
                (x - y).abs() < 1e-6 * (1.0 + x.abs()),
                "node {j}: {x} vs {y}"
            );
        }
    }
}

/// Largest position difference, m, of the states of `path` at its samples' τ from a fine RK4
/// integration of the same law (`fine` steps per sample interval).
fn sample_position_error(
    solver: &MinEnergySolver,
    setup: &super::Setup,
    c: &[f64; 3],
    samples: &[PathSample],
    fine: usize,
) -> f64 {
    let intervals = samples.len() - 1;
    let h = setup.tau_f / (intervals * fine) as f64;
    let mut a = setup.start;
    let mut worst: f64 = 0.0;
    for (i, s) in samples.iter().enumerate() {
        worst = worst.max(libm::hypot(s.x - a[0], s.y - a[1]));
        if i < intervals {
            for _ in 0..fine {
                a = solver.rk4_state_step(&a, c, h, setup.max_curvature);
            }
        }
    }
    worst
}

#[test]
fn samples_are_the_solved_steps_with_dense_output() {
    let (problem, mut solver, setup) = p1_problem((-300.0, 200.0, 1.0), 500.0);
    // Fewer sample intervals than steps and more: samples between steps and several per step.
    for count in [40, 400] {
        let mut samples = Vec::new();
        let path = solver.solve(&problem, None, count, &mut samples).unwrap();
        let c = [
            path.coefficients.c1,
            path.coefficients.c2,
            path.coefficients.c3,
        ];
        assert_eq!(samples.len(), count);
        assert_ne!(
            setup.steps % (count - 1),
            0,
            "the test needs samples between steps"
        );
        // The last sample is the solved end point, bit for bit.
        let end = solver.integrate(&setup, &c, setup.steps).state;
        let last = samples.last().unwrap();
        assert_eq!([last.x, last.y, last.psi], end);
        // The solver grid's own error at its nodes, against 64 substeps per step.
        let nodes = {
            let (h, fine) = (setup.tau_f / setup.steps as f64, 64);
            let (mut a, mut f) = (setup.start, setup.start);
            let mut worst: f64 = 0.0;
            for _ in 0..setup.steps {
                a = solver.rk4_state_step(&a, &c, h, setup.max_curvature);
                for _ in 0..fine {
                    f = solver.rk4_state_step(&f, &c, h / fine as f64, setup.max_curvature);
                }
                worst = worst.max(libm::hypot(a[0] - f[0], a[1] - f[1]));
            }
            worst
        };
        // Dense output is fourth order like the steps: between steps no worse than twice the
        // grid's error at its nodes; and both a small part of the replay check's tolerance, so
        // that check measures the law, not its sampling.
        let between = sample_position_error(&solver, &setup, &c, &samples, 64);
        assert!(
            between <= 2.0 * nodes + 1e-12,
            "{between} m vs {nodes} m at the nodes"
        );
        assert!(between < REPLAY_POSITION_TOLERANCE / 100.0, "{between} m");
    }
}
