// @ts-check
// The messages between the page and its Web Workers (www/js/montecarlo-worker.js), as JSDoc types
// shared by the worker, the compute client (compute.js) and the Monte Carlo panel (mc.js). One
// worker answers plans, simulations, release maps, CARPs and reach maps; the Monte Carlo workers
// fly blocks of a campaign handed out by the panel's schedule (mc-schedule.js).
//
// A campaign of R runs is cut into B blocks (block b = runs b, b + B, b + 2B, …: the core's
// shard b of B, `MonteCarlo.shard`). The panel hands block 0 first and then the next block to
// whichever worker is free. The worker that flies block 0 keeps it (the "keeper") and merges
// into it the blocks it flies later itself; the other workers send their blocks' records, which
// the panel hands to the keeper at the end ('merge'); the keeper then reports the statistics of
// the whole campaign, which are the unsplit campaign's exactly (every run is a pure function of
// the seed and its run number; `MonteCarlo.merge` checks each record), and serves the replays.
// This module has no code: it only names the shapes.

/**
 * @typedef {import('../../pkg/web/parafoil_planner.js').Scenario} Scenario
 * @typedef {import('../../pkg/web/parafoil_planner.js').CampaignSpec} CampaignSpec
 * @typedef {import('../../pkg/web/parafoil_planner.js').CampaignRecords} CampaignRecords
 * @typedef {import('../../pkg/web/parafoil_planner.js').CampaignResult} Statistics
 * @typedef {import('../../pkg/web/parafoil_planner.js').Plan} Plan
 * @typedef {import('../../pkg/web/parafoil_planner.js').Flight} Flight
 * @typedef {import('../../pkg/web/parafoil_planner.js').MarginMap} MarginMap
 * @typedef {import('../../pkg/web/parafoil_planner.js').MarginMapSpec} MarginMapSpec
 * @typedef {import('../../pkg/web/parafoil_planner.js').Carp} Carp
 * @typedef {import('../../pkg/web/parafoil_planner.js').ReachMapSpec} ReachMapSpec
 * @typedef {import('../../pkg/web/parafoil_planner.js').ReachMapResult} ReachMapResult
 */

/**
 * Which runs a block holds: the core's shard `index` of `count`.
 * @typedef {{ index: number, count: number }} Block
 */

/**
 * A ParafoilError's fields as plain data (structured clone keeps only an Error's message).
 * @typedef {{ code: string, path: string | null, line: number | null, column: number | null, reason: string }} ErrorFields
 */

/**
 * Page → worker.
 * @typedef {{ type: 'block', id: number, scenario: Scenario, campaign: CampaignSpec, block: Block }} BlockRequest
 *   fly one block of campaign `id`
 * @typedef {{ type: 'merge', id: number, records: CampaignRecords[] }} MergeRequest
 *   to the keeper of campaign `id`: the other workers' records; answered by 'done'
 * @typedef {{ type: 'cancel', id: number }} CancelRequest
 *   stop campaign (or reach map) `id`
 * @typedef {{ type: 'runScenario', id: number, run: number }} ReplayRequest
 *   to the keeper of the last campaign: run `run` as a single scenario
 * @typedef {{ type: 'plan' | 'simulate' | 'carp', id: number, scenario: Scenario }} ScenarioRequest
 * @typedef {{ type: 'map', id: number, scenario: Scenario, params: MarginMapSpec }} MapRequest
 * @typedef {{ type: 'reach', id: number, scenario: Scenario, spec: ReachMapSpec }} ReachRequest
 *   a newer 'reach' or a 'cancel' of its id stops the one running
 * @typedef {BlockRequest | MergeRequest | CancelRequest | ReplayRequest | ScenarioRequest | MapRequest | ReachRequest} ToWorker
 */

/**
 * Worker → page.
 * @typedef {{ type: 'ready', version: string }} Ready
 * @typedef {{ type: 'progress', id: number, block: number, done: number, total: number }} BlockProgress
 *   runs of block `block` flown so far
 * @typedef {{ type: 'blockDone', id: number, block: number, keeper: boolean }} BlockDone
 *   the block is held by this worker: it is block 0 (`keeper`) or merged into this worker's block 0
 * @typedef {{ type: 'records', id: number, block: number, records: CampaignRecords }} BlockRecords
 *   a block flown by a worker that is not the keeper
 * @typedef {{ type: 'done', id: number, stats: Statistics, elapsed_ms: number }} CampaignDone
 *   from the keeper, after 'merge': the whole campaign
 * @typedef {{ type: 'cancelled', id: number }} Cancelled
 * @typedef {{ type: 'scenario', id: number, scenario: Scenario }} ReplayScenario
 * @typedef {{ type: 'plan', id: number, plan: Plan, elapsed_ms: number }} PlanAnswer
 * @typedef {{ type: 'flight', id: number, flight: Flight, elapsed_ms: number }} FlightAnswer
 * @typedef {{ type: 'map', id: number, map: MarginMap, elapsed_ms: number }} MapAnswer
 * @typedef {{ type: 'carp', id: number, carp: Carp, elapsed_ms: number }} CarpAnswer
 * @typedef {{ type: 'reachProgress', id: number, rows_done: number, rows: number }} ReachProgress
 * @typedef {{ type: 'reach', id: number, result: ReachMapResult, elapsed_ms: number }} ReachAnswer
 * @typedef {{ type: 'reachCancelled', id: number }} ReachCancelled
 * @typedef {{ type: 'error', id: number | null, message: string, error: ErrorFields | null }} WorkerError
 *   id null: the worker could not load the package
 * @typedef {Ready | BlockProgress | BlockDone | BlockRecords | CampaignDone | Cancelled | ReplayScenario | PlanAnswer
 *   | FlightAnswer | MapAnswer | CarpAnswer | ReachProgress | ReachAnswer | ReachCancelled | WorkerError} FromWorker
 */

export {};
