// @ts-check
// The Monte Carlo panel's schedule (pure, no DOM; tests/js/mc_schedule.test.mjs): a campaign's
// runs cut into blocks (the core's interleaved shards: block b of B holds runs b, b + B, …) that
// are handed out one at a time to whichever worker is free, block 0 first. The worker that gets
// block 0 is the keeper (protocol.js): it merges the blocks it flies later itself, and the
// records of the others are handed to it at the end.
//
// Why interleaved shards and not contiguous ranges: the package's MonteCarlo flies shards
// (`shard(index, count)`), and interleaving spreads the slow runs (replans) evenly over blocks.
// Why several blocks per worker: a worker whose package loads late, or that draws slow runs,
// takes fewer blocks instead of holding back the end of the campaign (fixed interleaves would
// wait for the slowest shard).

/** Most blocks: the core's MAX_SHARDS (src/montecarlo.rs). */
export const MAX_BLOCKS = 256;
/** Blocks per worker: enough for the last blocks to even out the workers' finishing times. */
export const BLOCKS_PER_WORKER = 8;

/**
 * Number of blocks for `runs` runs over `workers` workers (1 for 1 run, never an empty block).
 * @param {number} runs @param {number} workers
 */
export function blockCount(runs, workers) {
  return Math.max(1, Math.min(runs, MAX_BLOCKS, Math.max(1, workers) * BLOCKS_PER_WORKER));
}

/**
 * Number of runs in block `index` of `count` for a campaign of `runs` runs.
 * @param {number} runs @param {number} index @param {number} count
 */
export function blockRuns(runs, index, count) {
  return Math.max(0, Math.ceil((runs - index) / count));
}

/**
 * @template R the records a block's worker sends back
 */
export class Schedule {
  /**
   * @param {number} runs runs of the campaign
   * @param {number} workers workers that may take part (sets the block count)
   */
  constructor(runs, workers) {
    this.runs = runs;
    this.count = blockCount(runs, workers);
    /** Next block to hand out. */
    this.next = 0;
    /** @type {Map<number, number>} block → worker flying it */
    this.flying = new Map();
    /** @type {Map<number, number>} block → runs flown so far */
    this.flown = new Map();
    /** @type {Set<number>} blocks finished */
    this.finished = new Set();
    /** @type {R[]} records of the finished blocks not held by the keeper */
    this.records = [];
    /** @type {number | null} the worker flying (or holding) block 0 */
    this.keeper = null;
    /** @type {Set<number>} workers that flew a block */
    this.workersUsed = new Set();
  }

  /**
   * The next block for `worker`, or null when every block is handed out.
   * @param {number} worker
   * @returns {import('./protocol.js').Block | null}
   */
  take(worker) {
    if (this.next >= this.count) return null;
    const index = this.next++;
    if (index === 0) this.keeper = worker;
    this.flying.set(index, worker);
    this.flown.set(index, 0);
    this.workersUsed.add(worker);
    return { index, count: this.count };
  }

  /** Progress of one block. @param {number} block @param {number} done runs flown */
  progress(block, done) {
    if (this.flying.has(block)) this.flown.set(block, done);
  }

  /**
   * Block `block` finished: `records` when its worker sends them (not the keeper's).
   * @param {number} block
   * @param {R | null} records
   */
  done(block, records) {
    const worker = this.flying.get(block);
    if (worker === undefined) throw new Error(`block ${block} is not being flown`);
    this.flying.delete(block);
    this.flown.set(block, blockRuns(this.runs, block, this.count));
    this.finished.add(block);
    if (records !== null) this.records.push(records);
  }

  /** Runs flown so far over every block. */
  doneRuns() {
    let sum = 0;
    for (const n of this.flown.values()) sum += n;
    return sum;
  }

  /** Every block is flown: the keeper can merge. */
  complete() {
    return this.finished.size === this.count;
  }

  /** The workers flying a block now. */
  busyWorkers() {
    return new Set(this.flying.values());
  }
}
