/// <reference lib="esnext.disposable" />
/* tslint:disable */
/* eslint-disable */

/** A Monte Carlo campaign (generated from the Rust `CampaignDoc`, the form documents are read in). */
export type CampaignSpec = CampaignDoc;
/** How a wind speed cap applies (the Rust `CapRule`). */
export type WindCapRule = CapRule;
/** A plan (the Rust `api::PlanOutput`). */
export type Plan = PlanOutput;
/** A point of the run-in with its opening point (the Rust `drop_plan::TrackPointOutput`). */
export type CarpPoint = TrackPointOutput;
/** A release window (the Rust `drop_plan::WindowOutput`). */
export type CarpWindow = WindowOutput;
/** One drop of a campaign (the Rust `montecarlo::RunResult`). */
export type RunRecord = RunResult;
/** Every error the package throws. `path` is the JSON path or argument at fault (`release.heading_deg`, `pick`), `line`/`column` the position in text input, `reason` the message without its location. */
export class ParafoilError extends Error {
    constructor(message: string, details?: { code?: ErrorCode; path?: string | null; line?: number | null; column?: number | null; reason?: string });
    readonly name: "ParafoilError";
    readonly code: ErrorCode;
    readonly path: string | null;
    readonly line: number | null;
    readonly column: number | null;
    readonly reason: string;
    toJSON(): { name: "ParafoilError"; code: ErrorCode; path: string | null; line: number | null; column: number | null; reason: string; message: string };
}


/**
 * A campaign document as written: [`CampaignSpec`]'s fields, plus the two release fields of
 * documents written before `release_dispersion` ([`LegacyRelease`] says what they mean). Naming
 * both the old fields and `release_dispersion` is an error.
 */
export interface CampaignDoc {
    /**
     * Number of drops (default 100).
     */
    runs?: number | null;
    /**
     * Campaign seed (default 1).
     */
    seed?: number | null;
    /**
     * Where each drop starts (default `around-release`; `paper-square` is the paper's protocol).
     */
    release_dispersion?: ReleaseDispersion | null;
    /**
     * Old documents: the side of the paper's square, m (use `release_dispersion`).
     */
    position_square_m?: number | null;
    /**
     * Old documents: a uniform random heading (use `release_dispersion`).
     */
    random_heading?: boolean | null;
    /**
     * 1σ of the mass dispersion, fraction (eq. 105: 0.1).
     */
    mass_sigma?: number | null;
    /**
     * 1σ of the C_L dispersion, fraction (eq. 106: 0.05).
     */
    lift_sigma?: number | null;
    /**
     * 1σ of the C_D dispersion, fraction (eq. 106: 0.05).
     */
    drag_sigma?: number | null;
    /**
     * Bound of the wind-error random walk as a fraction of V0 (eq. 107: 0.2).
     */
    wind_error_fraction?: number | null;
    /**
     * Reading of the wind-error walk: `soft` (default) or `bound`.
     */
    wind_error_model?: WindErrorModel | null;
    /**
     * Navigation errors of Table 3 (default on).
     */
    navigation?: boolean | null;
    /**
     * Gust 1σ, m/s (default 0).
     */
    gust_mps?: number | null;
    /**
     * Override the scenario's control mode (`null` keeps it).
     */
    longitudinal_control?: boolean | null;
    /**
     * Override the scenario's guidance (`null` keeps it).
     */
    guidance?: GuidanceKind | null;
}

/**
 * A complete drop scenario.
 */
export interface Scenario {
    /**
     * The canopy.
     */
    canopy?: CanopyChoice;
    /**
     * The a priori wind (also the truth wind, plus `errors`).
     */
    wind: WindSource;
    /**
     * Wind speed cap, m/s; `None` (the default) leaves the winds as given. How it applies is
     * `wind_speed_cap_rule` ([`crate::wind::cap`]).
     */
    wind_speed_cap_mps?: number | null;
    /**
     * How the cap applies: clip the levels the drop flies through (default) or scale the whole
     * profile (the paper's Sec. VI protocol).
     */
    wind_speed_cap_rule?: CapRule;
    /**
     * Where the target is on Earth (optional).
     */
    target?: TargetLocation | null;
    /**
     * Required final heading, degrees true; `null`/absent = into the surface wind.
     */
    final_heading_deg?: number | null;
    /**
     * The release.
     */
    release?: Release;
    /**
     * Guidance law (default `adaptive`; `paper` is the published algorithm).
     */
    guidance?: GuidanceKind;
    /**
     * Switches of the paper guidance's additions overriding `guidance`'s (README, "Departures
     * from the paper"); ignored by the baselines.
     */
    guidance_options?: GuidanceOptions;
    /**
     * Longitudinal (symmetric brake) control on/off.
     */
    longitudinal_control?: boolean;
    /**
     * Planner and guidance options.
     */
    options?: Options;
    /**
     * Truth dispersions for a single simulated drop.
     */
    errors?: Dispersions;
    /**
     * Seed for every random draw of the simulation.
     */
    seed?: number | bigint;
    /**
     * Monte Carlo campaign settings (dispersions and their sizes); absent = drops dispersed
     * around this scenario's release with the paper's model dispersions
     * ([`campaign::CampaignSpec::default`]).
     */
    campaign?: CampaignSpec | null;
    /**
     * The aircraft at release (drop planning, [`crate::drop_plan`]); absent: the canopy flies
     * at trim at `release`.
     */
    aircraft?: AircraftSpec;
    /**
     * The deployment from exit to a flying canopy (needs `aircraft`).
     */
    deployment?: DeploymentChoice;
    /**
     * The aircraft's run-in for the CARP and release window (needs `aircraft`).
     */
    run_in?: RunInSpec;
    /**
     * Grid and dispersions of the probability-of-reach map.
     */
    reach_map?: ReachMapSpec;
}

/**
 * A finished reach map.
 */
export interface ReachMapResult {
    /**
     * The grid and dispersions used.
     */
    spec: Required<ReachMapSpec>;
    /**
     * Realisations whose deployment reached the ground first, or whose flare could not be
     * predicted (counted as not reaching).
     */
    failed_realisations: number;
    /**
     * Height where the guidance's plans end and its landing flare starts, m (0: no flare): a
     * realisation reaches when its η above this height, from a start moved by its own canopy's
     * flare offset ([`PlannedFlare`]), is at least the reserve.
     */
    flare_height_m: number;
    /**
     * Largest probability on the grid.
     */
    max_probability: number;
    /**
     * Contour pieces per level ("0.5", "0.9", "0.99"): [north, east, north, east] each.
     */
    contours: ContourOutput[];
    /**
     * Probability per point, index `i_north * resolution + i_east` (points include the edges).
     */
    probability: Float64Array;
}

/**
 * A guidance command at the edge (degrees).
 */
export interface GuidanceCommand {
    /**
     * Commanded bank σ, degrees (positive right).
     */
    bank_deg: number;
    /**
     * Commanded longitudinal control ε (brake fraction relative to trim).
     */
    longitudinal: number;
    /**
     * Guidance phase.
     */
    phase: Phase;
    /**
     * Current altitude margin η (NaN when not applicable).
     */
    altitude_margin: number;
    /**
     * Along-track error, m.
     */
    along_track_m: number;
    /**
     * Cross-track error, m.
     */
    cross_track_m: number;
}

/**
 * A margin map over release points.
 */
export interface MarginMap {
    /**
     * Cells per side.
     */
    resolution: number;
    /**
     * Half the side, m.
     */
    half_width_m: number;
    /**
     * Release altitude, m AGL.
     */
    altitude_agl_m: number;
    /**
     * Release heading, degrees.
     */
    heading_deg: number;
    /**
     * Share of cells with η ≥ 0.
     */
    feasible_fraction: number;
    /**
     * Height where the guidance's plans end and its landing flare starts, m (0: no flare); η
     * counts the height above it ([`PlannedFlare::plan_from`]).
     */
    flare_height_m: number;
    /**
     * η per cell, index `i_north * resolution + i_east`.
     */
    eta: Float64Array;
}

/**
 * A margin map request.
 */
export interface MarginMapSpec {
    /**
     * Half the side of the square map, m (centred on the target).
     */
    half_width_m: number;
    /**
     * Cells per side.
     */
    resolution: number;
}

/**
 * A navigation fix as the JS API and hardware-in-the-loop rigs send it (edge units).
 */
export interface NavigationInput {
    /**
     * Time since release, s.
     */
    time_s: number;
    /**
     * m north of the target.
     */
    north_m: number;
    /**
     * m east of the target.
     */
    east_m: number;
    /**
     * Height above the target's ground, m.
     */
    height_agl_m: number;
    /**
     * Heading, degrees true.
     */
    heading_deg: number;
    /**
     * Ground velocity north, m/s.
     */
    ground_velocity_north_mps?: number;
    /**
     * Ground velocity east, m/s.
     */
    ground_velocity_east_mps?: number;
}

/**
 * A plan as the fronts show it.
 */
export interface PlanOutput {
    /**
     * `energy-management`, `minimum-control-energy`, `modified-dubins`, `homing`,
     * `short-dubins` or `stretched-dubins`.
     */
    kind: PlanKind;
    /**
     * η ≥ 0.
     */
    reachable: boolean;
    /**
     * η (eq. 65) of the path planned.
     */
    altitude_margin: number;
    /**
     * Altitude to lose, m. For a plan the `adaptive` guidance made with its strong-wind
     * reserve (`strong_wind_reserve`), the energy height it was made at: its path (η, `tau_m`)
     * covers that less the reserve, which is left at the path's end.
     */
    tau_f_m: number;
    /**
     * τ_min, m.
     */
    tau_min_m: number;
    /**
     * τ_360, m.
     */
    tau_360_m: number;
    /**
     * The minimum-τ Dubins word.
     */
    word: string | null;
    /**
     * Required final heading, degrees true.
     */
    final_heading_deg: number;
    /**
     * Turn radius at the planning limit, m.
     */
    planning_turn_radius_m: number;
    /**
     * Turn radius at full ψ̇max, m (the R_min circles).
     */
    min_turn_radius_m: number;
    /**
     * Surface wind from-direction, degrees.
     */
    surface_wind_from_deg: number;
    /**
     * Surface wind speed, m/s (after the cap, if any: the wind planned with).
     */
    surface_wind_mps: number;
    /**
     * What the scenario's wind speed cap changed (`null`: the winds are the input's).
     */
    wind_adjustment: WindAdjustment | null;
    /**
     * Height where the plan ends and the landing flare starts, m (0: no flare). The series
     * go on past the plan's end with the flare's float, straight along the final heading to
     * touchdown.
     */
    flare_height_m: number;
    /**
     * τ per sample, m.
     */
    tau_m: Float64Array;
    /**
     * Ground frame north per sample, m.
     */
    north_m: Float64Array;
    /**
     * Ground frame east per sample, m.
     */
    east_m: Float64Array;
    /**
     * Height AGL per sample, m.
     */
    height_agl_m: Float64Array;
    /**
     * Ground heading per sample, degrees true.
     */
    heading_deg: Float64Array;
    /**
     * Reference bank per sample, degrees (positive right).
     */
    bank_deg: Float64Array;
    /**
     * Wind-fixed planning x per sample, m.
     */
    wind_fixed_x_m: Float64Array;
    /**
     * Wind-fixed planning y per sample, m.
     */
    wind_fixed_y_m: Float64Array;
}

/**
 * A plan made in flight, as recorded by [`simulate`].
 */
export interface InFlightPlan {
    /**
     * When, s after release.
     */
    time_s: number;
    /**
     * Kind (kebab-case).
     */
    kind: PlanKind;
    /**
     * η at that time.
     */
    altitude_margin: number;
    /**
     * Ground-frame north per sample, m (at most [`MAX_TRACK_SAMPLES`]; empty when the track
     * was not kept, see [`MAX_PLAN_TRACKS`]).
     */
    north_m: Float64Array;
    /**
     * Ground-frame east per sample, m.
     */
    east_m: Float64Array;
    /**
     * Height AGL per sample, m.
     */
    height_agl_m: Float64Array;
}

/**
 * A point of the run-in.
 */
export interface TrackPoint {
    /**
     * Distance from the entry point, m.
     */
    distance_m: number;
    /**
     * Time after the entry point at the run-in's ground speed, s.
     */
    time_s: number;
    /**
     * m north of the target.
     */
    north_m: number;
    /**
     * m east of the target.
     */
    east_m: number;
    /**
     * η at the opening state of a release here.
     */
    altitude_margin: number;
}

/**
 * A release window at the fronts.
 */
export interface WindowOutput {
    /**
     * Green light.
     */
    green: TrackPointOutput;
    /**
     * Red light.
     */
    red: TrackPointOutput;
    /**
     * The window holds at the entry point already.
     */
    open_at_entry: boolean;
    /**
     * The window still holds at the run-in's end.
     */
    open_at_end: boolean;
    /**
     * Red − green, s.
     */
    duration_s: number;
}

/**
 * A run that produced no landing.
 */
export interface RunFailure {
    /**
     * Run index.
     */
    run: number;
    /**
     * The error's category ([`crate::Error::reason`]: `no-touchdown`, `diverged`,
     * `impossible-state`, `non-finite-command`, `planning`, `invalid-parameter`, …), what
     * [`Statistics::failures_by_reason`] counts.
     */
    reason?: string;
    /**
     * Why, in full.
     */
    error: string;
}

/**
 * A simulated drop as the fronts show it.
 */
export interface Flight {
    /**
     * Guidance law flown.
     */
    guidance: GuidanceKind;
    /**
     * Landing point, m north of the target.
     */
    landing_north_m: number;
    /**
     * Landing point, m east of the target.
     */
    landing_east_m: number;
    /**
     * Miss distance, m.
     */
    miss_m: number;
    /**
     * Final heading, degrees true.
     */
    final_heading_deg: number;
    /**
     * Required final heading, degrees true.
     */
    required_heading_deg: number;
    /**
     * |final − required|, degrees.
     */
    heading_error_deg: number;
    /**
     * Touchdown horizontal (ground) speed, m/s.
     */
    touchdown_horizontal_mps: number;
    /**
     * Touchdown sink speed, m/s.
     */
    touchdown_vertical_mps: number;
    /**
     * Flight time, s.
     */
    flight_time_s: number;
    /**
     * Travel of the bank command over the flight, degrees (sum of its cycle-to-cycle changes:
     * how much the steering winch moved).
     */
    bank_travel_deg: number;
    /**
     * Travel of the brake command over the flight, fractions of full brake.
     */
    brake_travel: number;
    /**
     * Deterministic hash of the flight (hex), for reproducibility checks.
     */
    hash: string;
    /**
     * Names of the phase codes in `phase`.
     */
    phases: Phase[];
    /**
     * The plan made at release (paper guidance).
     */
    initial_plan: PlanOutput | null;
    /**
     * Plans made in flight (paper guidance), the one at release included.
     */
    plan_count: number;
    /**
     * The plans made in flight, in order: all of them up to [`MAX_FLIGHT_PLANS`], else every
     * k-th; ground tracks on at most [`MAX_PLAN_TRACKS`] of them, each decimated to at most
     * [`MAX_TRACK_SAMPLES`] samples (bounded memory whatever the replanning rate).
     */
    plans: InFlightPlan[];
    /**
     * The deployment when the scenario has an `aircraft`: where and when the canopy flies
     * (the flight's times and `flight_time_s` count from this opening, not from the exit).
     */
    opening: Opening | null;
    /**
     * Time, s.
     */
    t_s: Float64Array;
    /**
     * North, m.
     */
    north_m: Float64Array;
    /**
     * East, m.
     */
    east_m: Float64Array;
    /**
     * Height AGL, m.
     */
    height_agl_m: Float64Array;
    /**
     * Heading, degrees true.
     */
    heading_deg: Float64Array;
    /**
     * Bank σ, degrees.
     */
    bank_deg: Float64Array;
    /**
     * Longitudinal control ε (brake fraction relative to trim).
     */
    brake: Float64Array;
    /**
     * Altitude margin η.
     */
    altitude_margin: Float64Array;
    /**
     * Along-track error, m.
     */
    along_track_m: Float64Array;
    /**
     * Cross-track error, m.
     */
    cross_track_m: Float64Array;
    /**
     * Phase code per row (index into `phases`).
     */
    phase: Uint8Array;
}

/**
 * A track point with its opening point and, when the target is located, lat/lon.
 */
export interface TrackPointOutput extends TrackPoint {
    /**
     * Latitude of the release point, degrees (when the target is located).
     */
    latitude_deg: number | null;
    /**
     * Longitude, degrees.
     */
    longitude_deg: number | null;
    /**
     * Where the canopy flies (opening point), m north.
     */
    opening_north_m: number;
    /**
     * Opening point, m east.
     */
    opening_east_m: number;
}

/**
 * An aircraft track: a straight line through a point with a heading.
 */
export interface Track {
    /**
     * A point of the track, m north of the target.
     */
    through_north_m: number;
    /**
     * A point of the track, m east of the target.
     */
    through_east_m: number;
    /**
     * Track heading, degrees true.
     */
    heading_deg: number;
    /**
     * Search this far either side of the point, m.
     */
    half_length_m: number;
}

/**
 * CARP and release windows of the scenario's run-in.
 */
export interface Carp {
    /**
     * The CARP (null when nothing on the run-in reaches the target with the reserve).
     */
    carp: TrackPointOutput | null;
    /**
     * Every window, in track order.
     */
    windows: WindowOutput[];
    /**
     * η required at opening.
     */
    reserve: number;
    /**
     * Run-in entry point, m north / east.
     */
    entry_north_m: number;
    /**
     * Entry, m east.
     */
    entry_east_m: number;
    /**
     * Run-in heading, degrees true.
     */
    heading_deg: number;
    /**
     * Run-in length, m.
     */
    length_m: number;
    /**
     * Ground speed, m/s.
     */
    ground_speed_mps: number;
    /**
     * Release height AGL, m.
     */
    altitude_agl_m: number;
    /**
     * The deployment of any release on this run-in: opening point minus release point, m.
     */
    opening_offset_north_m: number;
    /**
     * Opening offset east, m.
     */
    opening_offset_east_m: number;
    /**
     * Opening height AGL, m.
     */
    opening_height_agl_m: number;
    /**
     * Opening heading, degrees true.
     */
    opening_heading_deg: number;
    /**
     * Deployment time, s.
     */
    deployment_time_s: number;
    /**
     * Height where the guidance's plans end and its landing flare starts, m (0: no flare);
     * η counts the height above it, from a start moved by what the flare floats beyond the
     * glide it replaces ([`PlannedFlare::offset`]).
     */
    flare_height_m: number;
    /**
     * η evaluations made.
     */
    evaluations: number;
}

/**
 * Deployment parameters (scenario `deployment`, or a preset's).
 */
export interface DeploymentSpec {
    /**
     * Exit velocity relative to the aircraft along its heading, m/s (negative: backwards).
     */
    exit_velocity_mps?: number;
    /**
     * Drag area C_D S during the fall (payload, plus drogue if any), m².
     */
    fall_drag_area_m2: number;
    /**
     * Fall time from exit to the start of the main canopy's inflation, s.
     */
    fall_time_s: number;
    /**
     * Start inflating as soon as the height falls to this, m AGL (drogue-delayed openings;
     * absent: by time only).
     */
    inflate_below_agl_m?: number | null;
    /**
     * Inflation (filling) time, s.
     */
    inflation_time_s: number;
    /**
     * Exponent j of the drag-area growth (t/t_f)^j; 1 = linear.
     */
    inflation_exponent?: number;
    /**
     * Heading the guided flight starts with.
     */
    opening_heading?: OpeningHeading;
}

/**
 * Errors the guidance does not know about (truth dispersions of one drop).
 */
export interface Dispersions {
    /**
     * Navigation errors of Table 3 on/off.
     */
    navigation?: boolean;
    /**
     * Bound of the wind-error random walk as a fraction of V0 (paper: 0.2; 0 = off).
     */
    wind_error_fraction?: number;
    /**
     * Reading of the walk: `soft` (default) or `bound` (|W̃| held at the bound, Fig. 13).
     */
    wind_error_model?: WindErrorModel;
    /**
     * Gust standard deviation, m/s (0 = off).
     */
    gust_mps?: number;
    /**
     * True mass / nominal mass.
     */
    mass_factor?: number;
    /**
     * True C_L / nominal.
     */
    lift_factor?: number;
    /**
     * True C_D / nominal.
     */
    drag_factor?: number;
}

/**
 * Glide performance of a canopy: validated figures the page shows.
 */
export interface GlidePerformance {
    /**
     * Straight-glide angle γ_G, degrees (negative).
     */
    glide_angle_deg: number;
    /**
     * Straight-glide sink rate at the reference density, m/s.
     */
    sink_rate_mps: number;
    /**
     * Minimum turn radius at full ψ̇max, m.
     */
    min_turn_radius_m: number;
    /**
     * Turn radius at the planning limit, m.
     */
    planning_turn_radius_m: number;
    /**
     * Altitude a full turn at the planning limit costs, m (τ_360).
     */
    altitude_per_turn_m: number;
}

/**
 * How a campaign disperses the start of each drop.
 */
export type ReleaseDispersion = { kind: "around-release"; sigma_north_m?: number | null; sigma_east_m?: number | null; cep_m?: number | null; heading_sigma_deg?: number; random_heading?: boolean } | { kind: "paper-square"; half_width_m?: number; random_heading?: boolean };

/**
 * How a wind speed cap changes a profile.
 */
export type CapRule = "clip-flown" | "scale-profile";

/**
 * Landing statistics (miss distances about the target, not about the mean impact point), over
 * the runs that landed; `failed_runs` says how many did not (and `failures_by_reason` why).
 */
export interface Statistics {
    /**
     * Runs counted (landed).
     */
    runs: number;
    /**
     * Runs that failed (no landing; not in any figure below).
     */
    failed_runs: number;
    /**
     * Failed runs by [`super::RunFailure::reason`] (filled by [`super::Campaign::statistics`]; empty from
     * [`Statistics::of`], which sees no reasons).
     */
    failures_by_reason: Record<string, number>;
    /**
     * Runs released with η < 0 (target unreachable from the start).
     */
    unreachable_runs: number;
    /**
     * Mean miss, m.
     */
    miss_mean_m: number;
    /**
     * Median miss, m.
     */
    miss_median_m: number;
    /**
     * 90th percentile miss, m.
     */
    miss_p90_m: number;
    /**
     * Largest miss, m.
     */
    miss_max_m: number;
    /**
     * Radius about the target holding 50 % of the landings, m.
     */
    cep50_m: number;
    /**
     * Radius about the target holding 90 % of the landings, m.
     */
    cep90_m: number;
    /**
     * Minimum turn radius used for the next two, m.
     */
    rmin_m: number;
    /**
     * Share of landings within R_min.
     */
    within_rmin: number;
    /**
     * Share within 2 R_min.
     */
    within_2rmin: number;
    /**
     * Mean |final-heading error|, degrees.
     */
    heading_error_mean_deg: number;
    /**
     * Largest |final-heading error|, degrees.
     */
    heading_error_max_deg: number;
    /**
     * Mean touchdown horizontal speed, m/s.
     */
    touchdown_horizontal_mean_mps: number;
    /**
     * Mean touchdown sink speed, m/s.
     */
    touchdown_vertical_mean_mps: number;
    /**
     * Mean travel of the bank command per drop, degrees (control effort).
     */
    bank_travel_mean_deg: number;
    /**
     * Mean travel of the brake command per drop, fractions of full brake.
     */
    brake_travel_mean: number;
    /**
     * Mean landing point (north, east), m.
     */
    mean_landing_m: [number, number];
    /**
     * Landing covariance [nn, ne, ee], m².
     */
    landing_covariance_m2: [number, number, number];
}

/**
 * Named canopy presets.
 */
export type Preset = "parafoil-1" | "parafoil-2" | "snowflake" | "x-38";

/**
 * One drop of a campaign.
 */
export interface RunResult {
    /**
     * Run index.
     */
    run: number;
    /**
     * Seed that reproduces this run (with the campaign's scenario).
     */
    seed: number;
    /**
     * Landing point, m north of the target.
     */
    north_m: number;
    /**
     * Landing point, m east of the target.
     */
    east_m: number;
    /**
     * Miss distance, m.
     */
    miss_m: number;
    /**
     * |final heading − required heading|, degrees.
     */
    heading_error_deg: number;
    /**
     * Touchdown horizontal (ground) speed, m/s.
     */
    touchdown_horizontal_mps: number;
    /**
     * Touchdown sink speed, m/s.
     */
    touchdown_vertical_mps: number;
    /**
     * Travel of the bank command over the flight, degrees (the control effort a miss does not
     * show; `sim::drop::DropOutcome::bank_travel`).
     */
    bank_travel_deg: number;
    /**
     * Travel of the brake command over the flight, fractions of full brake.
     */
    brake_travel: number;
    /**
     * Altitude margin at release (a priori wind, nominal canopy).
     */
    release_margin: number;
    /**
     * Index of the wind profile used (into the campaign's set).
     */
    wind_index: number;
    /**
     * Whether the run failed (no landing: see `Campaign::failures`).
     */
    failed: boolean;
}

/**
 * One entry of a multi-sounding input.
 */
export interface SoundingSummary {
    /**
     * 0-based index to pass as `pick`.
     */
    index: number;
    /**
     * Station metadata.
     */
    station: Station;
    /**
     * Observation time, normalised.
     */
    time: string | null;
    /**
     * Levels after cleaning.
     */
    level_count: number;
    /**
     * Levels that carry a wind.
     */
    wind_level_count: number;
}

/**
 * One field of the scenario document (or of one of its objects).
 */
export interface SchemaField {
    /**
     * The JSON name (`release`, `altitude_agl_m`).
     */
    name: string;
    /**
     * Whether a document must give it (only the scenario's `wind`).
     */
    required: boolean;
    /**
     * The fields of its object, when it is one object type (`release`, `options`, …); empty for
     * numbers, strings, switches and choices of several shapes (`wind`, `canopy`, `deployment`).
     */
    fields: SchemaField[];
}

/**
 * One level a cap changed.
 */
export interface CappedLevel {
    /**
     * Height, m AGL.
     */
    height_agl_m: number;
    /**
     * Speed before the cap, m/s.
     */
    speed_before_mps: number;
    /**
     * Speed after, m/s.
     */
    speed_after_mps: number;
}

/**
 * One level as understood, for display.
 */
export interface ReportLevel {
    /**
     * Height, m MSL.
     */
    height_msl_m: number;
    /**
     * Height, m AGL.
     */
    height_agl_m: number;
    /**
     * From-direction, degrees true.
     */
    from_deg: number | null;
    /**
     * Speed, m/s.
     */
    speed_mps: number | null;
    /**
     * Toward component north, m/s.
     */
    toward_north_mps: number | null;
    /**
     * Toward component east, m/s.
     */
    toward_east_mps: number | null;
    /**
     * Air density from the level's pressure and temperature, kg/m³.
     */
    density_kg_m3: number | null;
}

/**
 * One level of a [`WindSource::Table`].
 */
export interface TableLevel {
    /**
     * Height above ground, m.
     */
    height_agl_m: number;
    /**
     * Meteorological from-direction, degrees true.
     */
    from_deg: number;
    /**
     * Wind speed, m/s.
     */
    speed_mps: number;
}

/**
 * One wind level as the planner uses it, for the fronts' wind views.
 */
export interface UsedWindLevel {
    /**
     * Height, m AGL.
     */
    height_agl_m: number;
    /**
     * From-direction, degrees true.
     */
    from_deg: number;
    /**
     * Speed, m/s.
     */
    speed_mps: number;
    /**
     * Toward component north, m/s.
     */
    toward_north_mps: number;
    /**
     * Toward component east, m/s.
     */
    toward_east_mps: number;
}

/**
 * Planner and guidance options; defaults are the paper's (Sec. IV and VI).
 */
export interface Options {
    /**
     * Above this altitude margin the planner manages energy (Sec. IV: 5).
     */
    energy_management_margin?: number;
    /**
     * Above this margin (and up to the energy-management one) minimum-control-energy paths are
     * planned; below it modified Dubins paths (Sec. IV: 1).
     */
    min_control_energy_margin?: number;
    /**
     * Replan when the tracking error exceeds this, m (Sec. VI: 10).
     */
    replan_threshold_m?: number;
    /**
     * Replan at most this often, Hz (Sec. VI: 0.2).
     */
    replan_rate_hz?: number;
    /**
     * Replan every guidance cycle instead (closed-loop guidance, Sec. IV).
     */
    replan_every_cycle?: boolean;
    /**
     * Guidance cycle rate, Hz.
     */
    guidance_rate_hz?: number;
    /**
     * Samples in a planned reference trajectory.
     */
    reference_samples?: number;
}

/**
 * Progress of a [`ReachMapJob`].
 */
export interface ReachProgress {
    /**
     * Rows done.
     */
    rows_done: number;
    /**
     * Rows in all.
     */
    rows: number;
    /**
     * All rows done.
     */
    finished: boolean;
}

/**
 * Progress of a chunked campaign.
 */
export interface Progress {
    /**
     * Runs done.
     */
    done: number;
    /**
     * Runs in all.
     */
    total: number;
    /**
     * All done.
     */
    finished: boolean;
}

/**
 * Something the parser trimmed, merged, skipped or assumed.
 */
export interface Warning {
    /**
     * 1-based line of the input the warning is about (0 when it concerns the whole input).
     */
    line: number;
    /**
     * What happened.
     */
    message: string;
}

/**
 * Station metadata; every field is optional because real files omit any of them.
 */
export interface Station {
    /**
     * Identifier (e.g. `OTX`, or the IGRA id `USM00072357`).
     */
    identifier: string | null;
    /**
     * WMO station number (e.g. 72786; 3808 for Camborne).
     */
    number: number | null;
    /**
     * Name from the title (e.g. `Spokane`).
     */
    name: string | null;
    /**
     * Latitude, degrees north.
     */
    latitude_deg: number | null;
    /**
     * Longitude, degrees east.
     */
    longitude_deg: number | null;
    /**
     * Station elevation, m MSL.
     */
    elevation_m: number | null;
}

/**
 * Switches of the paper guidance's additions that override those of `guidance` (`paper`: all
 * off, `adaptive`: all on); absent = the base's. Names and meanings:
 * [`crate::guidance::variant::Additions`] (README, "Departures from the paper").
 */
export interface GuidanceOptions {
    /**
     * [`Additions::wind_error_estimate`].
     */
    wind_error_estimate?: boolean;
    /**
     * [`Additions::periodic_replanning`].
     */
    periodic_replanning?: boolean;
    /**
     * [`Additions::final_heading_relaxation`].
     */
    final_heading_relaxation?: boolean;
    /**
     * [`Additions::measured_cross_track_rate`].
     */
    measured_cross_track_rate?: boolean;
    /**
     * [`Additions::short_middle_ccc`].
     */
    short_middle_ccc?: boolean;
    /**
     * [`Additions::stay_near_min_energy`].
     */
    stay_near_min_energy?: boolean;
    /**
     * [`Additions::bank_feed_forward`].
     */
    bank_feed_forward?: boolean;
    /**
     * [`Additions::energy_height`].
     */
    energy_height?: boolean;
    /**
     * [`Additions::eta_at_planning_rate`].
     */
    eta_at_planning_rate?: boolean;
    /**
     * [`Additions::wind_error_full_horizon`].
     */
    wind_error_full_horizon?: boolean;
    /**
     * [`Additions::wind_error_kalman`].
     */
    wind_error_kalman?: boolean;
    /**
     * [`Additions::relaxation_nearest_heading`].
     */
    relaxation_nearest_heading?: boolean;
    /**
     * [`Additions::wind_error_gate`].
     */
    wind_error_gate?: boolean;
    /**
     * [`Additions::cross_track_rate_gate`].
     */
    cross_track_rate_gate?: boolean;
    /**
     * [`Additions::landing_heading_fence`].
     */
    landing_heading_fence?: boolean;
    /**
     * [`Additions::stay_near_gate`].
     */
    stay_near_gate?: boolean;
    /**
     * [`Additions::performance_estimate`].
     */
    performance_estimate?: boolean;
    /**
     * [`Additions::cross_track_rate_blend`].
     */
    cross_track_rate_blend?: boolean;
    /**
     * [`Additions::short_dubins_approach`].
     */
    short_dubins_approach?: boolean;
    /**
     * [`Additions::late_plan_hold`].
     */
    late_plan_hold?: boolean;
    /**
     * [`Additions::landing_flare`].
     */
    landing_flare?: boolean;
    /**
     * [`Additions::stretched_dubins_fallback`].
     */
    stretched_dubins_fallback?: boolean;
    /**
     * [`Additions::landing_fence_radius_budget`].
     */
    landing_fence_radius_budget?: boolean;
    /**
     * [`Additions::lateral_final_glide`].
     */
    lateral_final_glide?: boolean;
    /**
     * [`Additions::turn_drift`].
     */
    turn_drift?: boolean;
    /**
     * [`Additions::strong_wind_reserve`].
     */
    strong_wind_reserve?: boolean;
}

/**
 * The aircraft at release (scenario `aircraft`).
 */
export interface AircraftSpec {
    /**
     * Ground speed, m/s.
     */
    ground_speed_mps: number;
    /**
     * True heading of the ground track, degrees (the aircraft flies this track).
     */
    heading_deg: number;
    /**
     * Release height above the target's ground, m (give this or `altitude_msl_m`).
     */
    altitude_agl_m?: number | null;
    /**
     * Release altitude above mean sea level, m (AGL = MSL − the ground elevation).
     */
    altitude_msl_m?: number | null;
}

/**
 * The canopy as users and JSON describe it (degrees, per-second fractions).
 */
export interface CanopySpec {
    /**
     * Display name.
     */
    name?: string;
    /**
     * Straight equilibrium-glide lift-to-drag ratio L/D = −1/tan γ_G (eq. 17).
     */
    glide_ratio: number;
    /**
     * Straight equilibrium-glide airspeed V0, m/s, at `reference_altitude_m` (eq. 20).
     */
    airspeed_mps: number;
    /**
     * ISA altitude (m MSL) whose density V0 refers to. Default 0 (sea level).
     */
    reference_altitude_m?: number;
    /**
     * Maximum turn rate ψ̇max, degrees per second.
     */
    max_turn_rate_deg_s: number;
    /**
     * Maximum bank-angle rate σ̇max, degrees per second.
     */
    max_bank_rate_deg_s: number;
    /**
     * Maximum longitudinal-control rate ε̇max, brake fraction per second (0.2 = 20 %/s).
     */
    max_brake_rate_per_s: number;
    /**
     * Bank response time constant τ_σ, seconds (eq. 7).
     */
    bank_time_constant_s: number;
    /**
     * Longitudinal response time constant τ_ε, seconds (eq. 8).
     */
    brake_time_constant_s: number;
    /**
     * Fraction of ψ̇max the planner may use (Sec. VI: 0.8).
     */
    planning_turn_fraction?: number;
    /**
     * Canopy area S, m² (truth simulation, eqs. 9–10).
     */
    area_m2: number;
    /**
     * Suspended mass (payload + canopy), kg.
     */
    mass_kg: number;
    /**
     * Symmetric brake fraction at trim (ε = 0). Default 0.7.
     */
    trim_brake?: number;
    /**
     * Least symmetric brake the longitudinal controller may command. Default 0.5.
     */
    min_brake?: number;
    /**
     * Most symmetric brake the longitudinal controller may command. Default 0.9.
     */
    max_brake?: number;
    /**
     * How C_L and C_D change with brake in the truth model (a reading of Sec. VI; see
     * [`BrakeModel`]). Default `rising-ld`.
     */
    brake_model?: BrakeModel;
}

/**
 * The canopy: a preset, optionally with some fields overridden, or a full specification.
 * Read field by field (`de.rs`): an unknown field, a canopy field beside `preset`, or a value
 * that is not an object is an error naming the field.
 */
export type CanopyChoice = { preset: Preset; overrides?: Partial<CanopySpec> } | CanopySpec;

/**
 * The chosen release point.
 */
export interface ReleasePoint {
    /**
     * m north of the target.
     */
    north_m: number;
    /**
     * m east of the target.
     */
    east_m: number;
    /**
     * Its altitude margin η.
     */
    altitude_margin: number;
    /**
     * Signed distance along the track from `through`, m.
     */
    along_track_m: number;
}

/**
 * The contour of one probability level.
 */
export interface ContourOutput {
    /**
     * Probability level.
     */
    level: number;
    /**
     * Pieces, each [north₁, east₁, north₂, east₂], m.
     */
    segments: [number, number, number, number][];
}

/**
 * The dispersions and grid of a reach map (scenario `reach_map`).
 */
export interface ReachMapSpec {
    /**
     * Realisations per grid point.
     */
    realisations?: number;
    /**
     * Seed of the realisations.
     */
    seed?: number;
    /**
     * Grid centre, m north of the target.
     */
    centre_north_m?: number;
    /**
     * Grid centre, m east of the target.
     */
    centre_east_m?: number;
    /**
     * Half the side of the square grid, m.
     */
    half_width_m?: number;
    /**
     * Points per side (the grid includes its edges).
     */
    resolution?: number;
    /**
     * η required at opening (0: just reachable).
     */
    reserve?: number;
    /**
     * 1σ of the constant wind bias, north and east each, m/s.
     */
    wind_error_mps?: number;
    /**
     * 1σ of the mass factor.
     */
    mass_sigma?: number;
    /**
     * 1σ of the C_L factor (L/D and airspeed follow).
     */
    lift_sigma?: number;
    /**
     * 1σ of the fall- and inflation-time factors.
     */
    deployment_time_sigma?: number;
    /**
     * 1σ of the aircraft ground speed, m/s.
     */
    ground_speed_sigma_mps?: number;
    /**
     * 1σ of the aircraft heading, degrees.
     */
    heading_sigma_deg?: number;
    /**
     * 1σ of the release point, north and east each, m.
     */
    release_sigma_m?: number;
}

/**
 * The release: where, how high and which way the canopy starts. The point is given one way:
 * `north_m`/`east_m`, `latitude_deg`/`longitude_deg` (with `target`), or
 * `bearing_deg`/`distance_m` from the target ([`geo::resolve_release`] fills north/east).
 */
export interface Release {
    /**
     * Release point north of the target, m (ground frame).
     */
    north_m?: number;
    /**
     * Release point east of the target, m.
     */
    east_m?: number;
    /**
     * Release point latitude, degrees north (instead of `north_m`/`east_m`; needs `target`).
     */
    latitude_deg?: number;
    /**
     * Release point longitude, degrees east.
     */
    longitude_deg?: number;
    /**
     * True bearing from the target to the release point, degrees (with `distance_m`).
     */
    bearing_deg?: number;
    /**
     * Distance from the target to the release point, m (with `bearing_deg`).
     */
    distance_m?: number;
    /**
     * Release height above the target's ground, m.
     */
    altitude_agl_m: number;
    /**
     * Initial heading, degrees true.
     */
    heading_deg: number;
}

/**
 * The results of one shard, to hand to another shard's [`Campaign::merge`].
 */
export interface CampaignRecords {
    /**
     * Fingerprint of the campaign (scenario, specification and winds; 53 bits, so that it is
     * exact as a JS number): [`Campaign::merge`] refuses another campaign's records.
     */
    campaign: number;
    /**
     * Per-run results, in run order.
     */
    results: RunResult[];
    /**
     * Runs that produced no landing, with the reason.
     */
    failures: RunFailure[];
}

/**
 * The run-in as the scenario gives it (`run_in`): an entry point and a length, or a line
 * through a point with a half-length either side. Heading, ground speed and altitude are the
 * `aircraft`'s.
 */
export interface RunInSpec {
    /**
     * Entry point, m north of the target (with `entry_east_m` and `length_m`).
     */
    entry_north_m?: number | null;
    /**
     * Entry point, m east of the target.
     */
    entry_east_m?: number | null;
    /**
     * Length of the run-in from the entry point, m.
     */
    length_m?: number | null;
    /**
     * A point of the line, m north (with `through_east_m` and `half_length_m`).
     */
    through_north_m?: number | null;
    /**
     * A point of the line, m east.
     */
    through_east_m?: number | null;
    /**
     * The run-in extends this far either side of the point, m; its entry is the near end.
     */
    half_length_m?: number | null;
    /**
     * η the window requires at opening (0: just reachable).
     */
    reserve?: number;
    /**
     * CARP objective; default the largest margin.
     */
    objective?: ReleaseObjective;
}

/**
 * The scenario document's fields and their defaults.
 */
export interface ScenarioSchema {
    /**
     * The top-level fields, in the order of the Rust type.
     */
    fields: SchemaField[];
    /**
     * What an absent field means: [`defaults`].
     */
    defaults: Record<string, unknown>;
    /**
     * Old field names still read as aliases, `[old, current]`
     * ([`crate::scenario::LEGACY_FIELD_NAMES`]); documents are written with the current names.
     */
    legacy_field_names: [string, string][];
}

/**
 * The scenario's `deployment`: a preset with optional overrides, or every parameter.
 */
export type DeploymentChoice = { preset: "static-line" | "drogue-delayed"; overrides?: Partial<DeploymentSpec> } | DeploymentSpec;

/**
 * The stable error codes as a type (the TypeScript `ErrorCode` union is generated from it):
 * one variant per entry of [`CODES`], in that order.
 */
export type ErrorCode = "invalid-value" | "malformed-input" | "invalid-scenario" | "parse-error" | "planning-failed" | "flight-failed" | "invalid-argument" | "internal" | "not-initialised" | "object-freed";

/**
 * The state at which the canopy flies at trim, and how it got there.
 */
export interface Opening {
    /**
     * m north of the target.
     */
    north_m: number;
    /**
     * m east of the target.
     */
    east_m: number;
    /**
     * Height AGL, m.
     */
    height_agl_m: number;
    /**
     * The same in degrees true.
     */
    heading_deg: number;
    /**
     * Time from release, s.
     */
    time_s: number;
    /**
     * Height lost from release, m.
     */
    altitude_loss_m: number;
    /**
     * When inflation began, s after release.
     */
    inflation_start_s: number;
    /**
     * Ground speed at the end of inflation (horizontal), m/s.
     */
    ground_speed_mps: number;
    /**
     * Sink speed at the end of inflation, m/s.
     */
    sink_mps: number;
}

/**
 * The wind input of a scenario.
 */
export type WindSource = { kind: "sounding"; text: string; pick?: number | null; ground_elevation_m?: number | null; station?: string | null; time?: string | null } | { kind: "constant"; from_deg: number; speed_mps: number; ground_elevation_m?: number | null } | { kind: "table"; levels: TableLevel[]; ground_elevation_m?: number | null };

/**
 * The winds the planner uses and what the cap changed (what the wind views draw).
 */
export interface WindUsed {
    /**
     * Every wind level, ascending, after the cap.
     */
    levels: UsedWindLevel[];
    /**
     * Ground elevation, m MSL.
     */
    ground_elevation_m: number;
    /**
     * What the cap changed (`None`: the winds are the input's).
     */
    adjustment: WindAdjustment | null;
    /**
     * Set when the winds stop below the release (the top level's wind is held up to it,
     * [`crate::wind::coverage::release_warning`]): the one coverage warning that needs the
     * scenario, so [`parse_wind`]'s report cannot hold it.
     */
    release_warning: string | null;
}

/**
 * Unit of the wind speed in the source text (levels always hold m/s).
 */
export type SpeedUnit = "knots" | "metres-per-second" | "kilometres-per-hour" | "miles-per-hour";

/**
 * What "best" means along a track.
 */
export type ReleaseObjective = { objective: "largest-margin" } | { objective: "closest-margin"; altitude_margin: number };

/**
 * What [`WindSource::build`] understood.
 */
export interface ParseReport {
    /**
     * Format (`uwyo-list-html`, …, `constant`, `table`).
     */
    format: string;
    /**
     * Human-readable format name.
     */
    format_label: string;
    /**
     * Station metadata (empty for constant/table).
     */
    station: Station;
    /**
     * Observation time, normalised.
     */
    time: string | null;
    /**
     * Wind speed unit of the input.
     */
    wind_units: SpeedUnit;
    /**
     * The header text the unit was decided from.
     */
    wind_units_header: string;
    /**
     * Ground elevation used, m MSL.
     */
    ground_elevation_m: number;
    /**
     * Where the ground elevation came from.
     */
    ground_elevation_source: string;
    /**
     * Levels above ground.
     */
    level_count: number;
    /**
     * Levels that carry a wind.
     */
    wind_level_count: number;
    /**
     * Levels that carry a density.
     */
    density_level_count: number;
    /**
     * Warnings from parsing and building.
     */
    warnings: Warning[];
    /**
     * The levels, ascending.
     */
    levels: ReportLevel[];
}

/**
 * What [`parse_wind`] understood, plus the list of soundings of a multi-sounding input.
 */
export interface WindReport extends ParseReport {
    /**
     * Every sounding of the input (one entry for single-sounding inputs).
     */
    soundings: SoundingSummary[];
}

/**
 * What `MonteCarlo.result()` returns: the landing statistics, the failures, and every run's
 * landing as columns in run order (failed runs included, with `failed` set).
 */
export interface CampaignResult extends Statistics {
    /**
     * The runs that produced no landing, with the reason.
     */
    failures: RunFailure[];
    /**
     * The seed of each run, as decimal text (seeds may exceed 2^53).
     */
    seed: string[];
    /**
     * Run index.
     */
    run: Float64Array;
    /**
     * Landing point, m north of the target (NaN for a failed run).
     */
    north_m: Float64Array;
    /**
     * Landing point, m east of the target.
     */
    east_m: Float64Array;
    /**
     * Miss distance, m.
     */
    miss_m: Float64Array;
    /**
     * |final heading − required heading|, degrees.
     */
    heading_error_deg: Float64Array;
    /**
     * 1 where the run failed (no landing), else 0.
     */
    failed: Uint8Array;
}

/**
 * What a cap changed (absent when it changed nothing).
 */
export interface WindAdjustment {
    /**
     * The rule applied.
     */
    rule: CapRule;
    /**
     * The cap, m/s.
     */
    cap_mps: number;
    /**
     * The factor every level was multiplied by ([`CapRule::ScaleProfile`] only).
     */
    factor: number | null;
    /**
     * Fastest level before the cap, m/s.
     */
    max_speed_before_mps: number;
    /**
     * Highest level the rule looked at, m AGL (the release's bracketing level for
     * [`CapRule::ClipFlown`], the top of the profile for [`CapRule::ScaleProfile`]).
     */
    considered_up_to_m: number;
    /**
     * Every level whose speed changed, ascending.
     */
    levels: CappedLevel[];
    /**
     * One sentence saying what changed, for the fronts to show.
     */
    notice: string;
}

/**
 * What kind of trajectory a plan is.
 */
export type PlanKind = "energy-management" | "minimum-control-energy" | "modified-dubins" | "homing" | "short-dubins" | "stretched-dubins";

/**
 * Where the target is on Earth (optional: used for display and GeoJSON/KML export only).
 */
export interface TargetLocation {
    /**
     * Latitude, degrees north.
     */
    latitude_deg: number;
    /**
     * Longitude, degrees east.
     */
    longitude_deg: number;
    /**
     * Ground elevation at the target, m MSL (overrides the sounding's station elevation).
     */
    elevation_m?: number | null;
}

/**
 * Which guidance flies the drop.
 */
export type GuidanceKind = "paper" | "adaptive" | "homing" | "t-approach";

/**
 * Which heading the guided flight starts with.
 */
export type OpeningHeading = "air-relative" | "aircraft";

/**
 * Which phase a guidance law is in (for records and colouring).
 *
 * The first three are the paper's trajectory types (Sec. IV, step 4: η > 5, 1 < η ≤ 5,
 * 0 ≤ η ≤ 1); homing, final approach and flare name the terminal and fallback modes shared
 * with the baselines; the short and stretched Dubins paths are additions of `adaptive` (last,
 * so that the others keep their codes and flight hashes).
 */
export type Phase = "energy-management" | "minimum-control-energy" | "modified-dubins" | "homing" | "final-approach" | "flare" | "short-dubins" | "stretched-dubins";

/**
 * Which reading of eq. 107's bounded random walk (see the module docs).
 */
export type WindErrorModel = "soft" | "bound";

/**
 * Which way L/D changes with brake (a reading of Sec. VI; [`crate::model::aero`] explains it).
 */
export type BrakeModel = "rising-ld" | "falling-ld";


/**
 * The guidance as an embeddable stepping object: `update(navigation)` each cycle returns the
 * command. Holds wasm memory: call `free()` when done.
 */
export class Guidance {
    free(): void;
    [Symbol.dispose](): void;
    /**
     * The scenario's guidance law, told the canopy, the a priori wind and the final heading.
     */
    constructor(scenario: Scenario | string);
    /**
     * One guidance cycle.
     */
    update(navigation: NavigationInput): GuidanceCommand;
}

/**
 * A Monte Carlo campaign run in chunks (`step(n)`), for a Web Worker that reports progress and
 * can stop. Holds wasm memory: call `free()` when done.
 */
export class MonteCarlo {
    free(): void;
    [Symbol.dispose](): void;
    /**
     * The same campaign as a collector: it flies nothing and only `merge`s every shard's
     * `records()` (a pool whose workers each fly one shard, as `runMonteCarlo` does); its
     * `result()` is then the unsplit campaign's exactly.
     */
    static collector(scenario: Scenario | string, campaign?: CampaignSpec | null): MonteCarlo;
    /**
     * Adds another shard's `records()` (each record checked against this campaign; nothing
     * is added when one is at fault). `result()` then counts them.
     */
    merge(records: CampaignRecords): void;
    /**
     * A campaign of `campaign` over `scenario`; without `campaign`, the scenario's `campaign`
     * block, else the defaults (drops dispersed around the scenario's release with the paper's
     * model dispersions; `release_dispersion: {kind: "paper-square"}` for the paper's protocol).
     */
    constructor(scenario: Scenario | string, campaign?: CampaignSpec | null);
    /**
     * Progress of this shard (of the whole campaign when it is not split).
     */
    progress(): Progress;
    /**
     * The per-run results and failures held so far, for another shard's `merge`.
     */
    records(): CampaignRecords;
    /**
     * Statistics and per-run landings of the drops so far.
     */
    result(): CampaignResult;
    /**
     * The scenario of run `run` as a single drop (release, heading, errors and seed drawn), so
     * that `simulate` replays it.
     */
    runScenario(run: number): Scenario;
    /**
     * Flies only runs `index`, `index + count`, … of the campaign (before the first `step`):
     * `count` workers each fly one shard, then one of them `merge`s the others' `records()`.
     * The merged result is the unsplit campaign's exactly.
     */
    shard(index: number, count: number): void;
    /**
     * Runs the (shard's) next `n` drops (`n` a whole number; 0 runs none).
     */
    step(n: number): Progress;
}

/**
 * A probability-of-reach map computed in chunks of rows (`step(rows)`), for a Web Worker;
 * several workers can each compute `rows(start, count)` of the same map. Holds wasm memory:
 * call `free()` when done.
 */
export class ReachMap {
    free(): void;
    [Symbol.dispose](): void;
    /**
     * The map of `spec` (absent fields: the scenario's `reach_map`, else the defaults).
     */
    constructor(scenario: Scenario | string, spec?: ReachMapSpec | null);
    /**
     * The finished map (any rows left are computed first): probabilities and contours.
     */
    result(): ReachMapResult;
    /**
     * Probabilities of rows `start..start + count`, row-major (for splitting over workers).
     */
    rows(start: number, count: number): Float64Array;
    /**
     * Computes the next `rows` rows.
     */
    step(rows: number): ReachProgress;
}

/**
 * Best release point along an aircraft track: the largest margin, or the one closest to
 * `desiredMargin`. `null` when no point of the track is feasible.
 */
export function bestRelease(scenario: Scenario | string, track: Track, desiredMargin?: number | null): ReleasePoint | null;

/**
 * The parameters of a named canopy preset (`parafoil-1`, `parafoil-2`, `snowflake`, `x-38`).
 */
export function canopyPreset(id: Preset): CanopySpec;

/**
 * Every canopy preset: `{ id, spec }[]`.
 */
export function canopyPresets(): { id: Preset; spec: CanopySpec }[];

/**
 * The CARP and release windows of the scenario's run-in (needs `aircraft` and `run_in`).
 */
export function carp(scenario: Scenario | string): Carp;

/**
 * Validates a canopy and returns its glide performance (throws naming `canopy.<field>`).
 */
export function glidePerformance(spec: CanopySpec): GlidePerformance;

/**
 * The soundings of a wind input, to choose `station`, `time` or `pick` from before parsing:
 * one entry for a single-sounding input.
 */
export function listSoundings(text: string): SoundingSummary[];

/**
 * η over a square of release points centred on the target (release altitude and heading from
 * the scenario); η ≥ 0 is feasible.
 */
export function marginMap(scenario: Scenario | string, spec: MarginMapSpec): MarginMap;

/**
 * Parses a wind sounding or CSV; `pick`, `station` and `time` choose a sounding of a
 * multi-sounding input (an FB product's station, a forecast's hour: ISO 8601 UTC).
 */
export function parseWind(text: string, pick?: number | null, groundElevationM?: number | null, station?: string | null, time?: string | null): WindReport;

/**
 * Plans the drop from the release (the first plan the guidance would make).
 */
export function plan(scenario: Scenario | string): Plan;

/**
 * What every absent scenario field means (`wind`, which has none, left out; `campaign` and
 * `reach_map` as used when absent).
 */
export function scenarioDefaults(): Record<string, unknown>;

/**
 * The scenario document's fields (with their objects' fields) and the defaults of every field
 * a document may leave out, read from the Rust types ([`crate::schema`]): for forms.
 */
export function scenarioSchema(): ScenarioSchema;

/**
 * Simulates the scenario's drop (truth model, navigation errors, the scenario's guidance).
 */
export function simulate(scenario: Scenario | string): Flight;

/**
 * Sounding `pick` of a page of several (University of Wyoming TEXT:LIST, IGRA 2) as a text of
 * its own, every other sounding's lines emptied: it parses, as sounding 0, to exactly that
 * sounding, with the same line numbers. `null` when the input holds one sounding or its
 * format keeps soundings otherwise (JSON, forecast products). For share links and saved pages
 * that carry the sounding the drop uses, not the page.
 */
export function singleSoundingText(text: string, pick: number): string | null;

/**
 * Installs the panic hook so that an unexpected panic shows in the console with its message.
 */
export function start(): void;

/**
 * The crate version.
 */
export function version(): string;

/**
 * The winds the planner, simulation and Monte Carlo use for this scenario (after its wind speed
 * cap, if any) and what the cap changed: what wind views should draw.
 */
export function windUsed(scenario: Scenario | string): WindUsed;


/** The instance type of a global class, or `never` where the consumer's `lib` lacks it (no DOM). */
type __Global<Name extends string> = typeof globalThis extends { [K in Name]: { prototype: infer T } } ? T : never;
type __WebAssembly<Name extends string> = typeof globalThis extends { WebAssembly: { [K in Name]: { prototype: infer T } } } ? T : never;
/** What `init()` accepts: a URL or request of the `.wasm` file, a fetch `Response`, its bytes or a compiled module. */
export type InitInput = __Global<'Request'> | string | __Global<'URL'> | __Global<'Response'> | ArrayBuffer | ArrayBufferView | __WebAssembly<'Module'>;
/** The raw wasm exports (internal: use the package's functions). */
export type InitOutput = { readonly memory: __WebAssembly<'Memory'>; readonly [name: string]: unknown };
/** What `initSync()` accepts: the `.wasm` bytes or a compiled module. */
export type SyncInitInput = ArrayBuffer | ArrayBufferView | __WebAssembly<'Module'>;



/**
 * Instantiates the given `module`, which can either be bytes or
 * a precompiled `WebAssembly.Module`.
 *
 * @param {{ module: SyncInitInput }} module - Passing `SyncInitInput` directly is deprecated.
 *
 * @returns {InitOutput}
 */
export function initSync(module: { module: SyncInitInput } | SyncInitInput): InitOutput;

/**
 * If `module_or_path` is {RequestInfo} or {URL}, makes a request and
 * for everything else, calls `WebAssembly.instantiate` directly.
 *
 * @param {{ module_or_path: InitInput | Promise<InitInput> }} module_or_path - Passing `InitInput` directly is deprecated.
 *
 * @returns {Promise<InitOutput>}
 */
export default function __wbg_init (module_or_path?: { module_or_path: InitInput | Promise<InitInput> } | InitInput | Promise<InitInput>): Promise<InitOutput>;

/** What runMonteCarlo accepts besides the scenario and campaign. */
export interface RunMonteCarloOptions {
  /** Called after every chunk of every worker with the runs done over all workers. */
  onProgress?: (progress: Progress) => void;
  /** Aborting terminates the workers and rejects the promise with the signal's reason. */
  signal?: { readonly aborted: boolean; readonly reason?: unknown; addEventListener(type: 'abort', listener: () => void): void; removeEventListener(type: 'abort', listener: () => void): void };
  /** Workers (1–256; default: Node the available cores, browsers navigator.hardwareConcurrency from 1 to 8; at most one per run). */
  workers?: number;
  /** Runs a worker flies between two progress reports (default 10). */
  chunk?: number;
}
/**
 * The campaign (`campaign` absent or null: the scenario's `campaign` block, else the defaults)
 * flown over a pool of workers (Node: worker_threads; browsers: module Web Workers, after
 * `init()`), the campaign's shards handed out to them and merged; resolves with the whole
 * campaign's `MonteCarlo.result()`, the same bits whatever the number of workers. Rejects with a
 * ParafoilError (bad scenario, campaign or options, a failed worker) or the abort reason.
 */
export function runMonteCarlo(scenario: Scenario | string, campaign?: CampaignSpec | null, options?: RunMonteCarloOptions): Promise<CampaignResult>;
