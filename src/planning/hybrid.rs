//! The hybrid planner (paper Sec. IV, steps 1–5): from the current wind-fixed configuration and
//! the altitude left, pick the trajectory type by the altitude margin η (eq. 65) and produce the
//! reference trajectory.
//!
//! | η | trajectory |
//! |---|---|
//! | η > 5 | energy management: Dubins path to a loiter circle (Sec. IV) |
//! | 1 < η ≤ 5 | minimum control energy (Sec. III.D–E), else modified Dubins |
//! | 0 ≤ η ≤ 1 | modified Dubins (Sec. III.F), else minimum control energy |
//! | η < 0 | homing: straight toward the target (unreachable, minimise the miss) |
//!
//! With [`Planner::short_dubins`] (an addition of the `adaptive` guidance, off by default and in
//! the paper), a margin just below zero (−[`SHORT_DUBINS_MARGIN`] ≤ η < 0 with brake,
//! −[`SHORT_DUBINS_MARGIN_LATERAL`] with lateral control only) gives the short Dubins plan
//! instead of homing ([`PlanKind::ShortDubins`]). With [`Planner::stretched_dubins`] (another),
//! where for 0 ≤ η ≤ 5 the preferred method and its fallback both give no reference and τ_f
//! is at most 1 + [`STRETCHED_DUBINS_MARGIN`] times τ_min, the least-altitude Dubins path with
//! its τ stretched onto τ_f ([`PlanKind::StretchedDubins`]).
//!
//! When every method tried fails the caller keeps its last good reference (the guidance does
//! that).
//! Thresholds are [`crate::guidance::variant::PaperSettings`] fields with the paper's defaults.

use serde::{Deserialize, Serialize};

use crate::model::canopy::Performance;
use crate::planning::dubins::{self, Config};
use crate::planning::energy_management;
use crate::planning::final_glide::FinalGlide;
use crate::planning::min_energy::{Coefficients, MinEnergyProblem, MinEnergySolver, Preference};
use crate::planning::modified_dubins;
use crate::planning::reference::{Reference, ReferencePoint};
use crate::planning::sampling::push_word_path;

/// Screened starts the planner lets the minimum-control-energy solver refine (it falls back on
/// the modified Dubins path when none converges, so a small budget keeps a plan cheap).
const PLANNING_STARTS: usize = 4;

/// How far below zero η may be for [`Planner::short_dubins`] to fly the short Dubins plan
/// rather than home, with brake: the altitude missing is at most this fraction of a full turn's
/// (τ_360). Homing from there lands up to a turn radius off and across the wind, and relaxing
/// the final heading (the `adaptive` guidance's `final_heading_relaxation`) lands on the target
/// but off the wind; the Dubins path held to the final heading lands a little short, into the
/// wind, and the along-track control (eq. 104) takes brake off to make part of it good. Chosen
/// on seed 3 of the experiment among 0.02, 0.05, 0.15, 0.2, 0.3 and 1 (the same window in both
/// modes; a finer relaxation grid tried in the same session, not landed, on): P2's lat+lon
/// landings more than 30° off the wind 11.2 % → 8.4 / 5.5 / 3.8 / 3.6 / 3.5 % from 0.02 to 0.3
/// at a mean miss of 10.27 → 10.39 / 10.11 / 10.42 / 10.47 / 10.80 m; 1 (no homing at all) sent
/// it to 26.3 m with 23 landings more than 90° off. The altitude missing must also be at most
/// this fraction of the path's own (τ_f ≥ (1 − m) τ_min), so that the reference's glide is at
/// most 1 / (1 − m) times flatter than the model's: near the ground, where τ_min is under a
/// turn's height, the window alone let a path much longer than the altitude left be squeezed
/// into it (found in review; seed 3: P2 lat+lon 9.65 → 9.29 m, lateral-only 20.89 → 20.48 m,
/// every P1 cell within 0.01 m).
pub const SHORT_DUBINS_MARGIN: f64 = 0.2;

/// [`SHORT_DUBINS_MARGIN`] with lateral control only: no brake makes any of the altitude
/// missing good, so every metre of it lands short. Chosen on seed 3 among 0.05, 0.1 and 0.2:
/// P2's lateral-only mean miss 20.8 m (switch off) → 21.3 / 22.4 / 23.3 m with its median
/// heading error 11.5° → 6.2° at all three.
pub const SHORT_DUBINS_MARGIN_LATERAL: f64 = 0.05;

/// How much longer than the least-altitude path's τ_min the altitude left τ_f may be for
/// [`Planner::stretched_dubins`] to fly that path stretched onto it, as a fraction of τ_min.
/// Below a turn's height the canopy is often on final approach, a little high, with the target
/// ahead: modified Dubins then finds no radius (a larger one shortens the least-altitude word, or
/// it stops existing, and the next word needs a full extra loop) and minimum control energy does
/// not converge; the paper keeps the last good plan, which the replans (10 m threshold, 5 s)
/// find failing again. The stretched path asks for a glide steeper than the model's by at most
/// 1 + m: the along-track control (eq. 104) adds brake to make it good, and what it cannot
/// lands the canopy long, into the wind. Chosen on seed 3 of the experiment among 0.15, 0.3,
/// 0.5 and 1 (P2 lat+lon 12.27 m without → 12.07 / 11.70 / 11.69 / 11.73 m, lateral-only
/// 20.48 → 19.93 / 19.84 / 19.98 / 20.13 m; p1-wind and p1-all within 0.01 m).
pub const STRETCHED_DUBINS_MARGIN: f64 = 0.3;

/// The short Dubins window for [`Planner::short_dubins`]: [`SHORT_DUBINS_MARGIN`] with brake
/// (`longitudinal_control`), else [`SHORT_DUBINS_MARGIN_LATERAL`].
pub fn short_dubins_window(longitudinal_control: bool) -> f64 {
    if longitudinal_control {
        SHORT_DUBINS_MARGIN
    } else {
        SHORT_DUBINS_MARGIN_LATERAL
    }
}

/// What kind of trajectory a plan is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(rename_all = "kebab-case")]
pub enum PlanKind {
    /// Loiter-circle energy management (η > 5).
    EnergyManagement,
    /// Minimum-control-energy path (1 < η ≤ 5).
    MinimumControlEnergy,
    /// Modified Dubins path (0 ≤ η ≤ 1).
    ModifiedDubins,
    /// Straight toward the target: not enough altitude (η < 0).
    Homing,
    /// The least-altitude Dubins path onto the final heading although it needs a little more
    /// altitude than is left (η just below 0, [`Planner::short_dubins`]), its τ compressed onto
    /// the altitude there is: a departure from the paper, which homes.
    ShortDubins,
    /// The least-altitude Dubins path onto the final heading although a little more altitude
    /// is left than it needs (0 ≤ η, τ_f ≤ (1 + [`STRETCHED_DUBINS_MARGIN`]) τ_min), its τ
    /// stretched onto the altitude there is, when modified Dubins and minimum control energy
    /// give no reference ([`Planner::stretched_dubins`]): a departure from the paper, which
    /// keeps the last good plan.
    StretchedDubins,
}

impl PlanKind {
    /// Kebab-case name used in JSON and on the page.
    pub fn id(self) -> &'static str {
        match self {
            PlanKind::EnergyManagement => "energy-management",
            PlanKind::MinimumControlEnergy => "minimum-control-energy",
            PlanKind::ModifiedDubins => "modified-dubins",
            PlanKind::Homing => "homing",
            PlanKind::ShortDubins => "short-dubins",
            PlanKind::StretchedDubins => "stretched-dubins",
        }
    }
}

/// The thresholds of Sec. IV.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// η above which energy is managed (5).
    pub energy_management: f64,
    /// η above which minimum-control-energy paths are preferred (1).
    pub min_control_energy: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            energy_management: 5.0,
            min_control_energy: 1.0,
        }
    }
}

/// A plan: its kind, the margins that chose it, and the reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Trajectory type.
    pub kind: PlanKind,
    /// Altitude margin η at planning time (eq. 65), of the path planned.
    pub altitude_margin: f64,
    /// Altitude to lose, m (τ_f). The planner's path covers all of it; a plan the guidance
    /// adopts with its strong-wind reserve
    /// ([`crate::guidance::variant::Additions::strong_wind_reserve`]) carries the energy height
    /// it was made at, and its path (η, τ_min, the reference) covers that less the reserve:
    /// `tau_f − reference.tau_end()` is left at the reference's end.
    pub tau_f: f64,
    /// Least altitude any Dubins word needs, m (τ_min, eq. 63).
    pub tau_min: f64,
    /// Altitude of one full turn at the planning limit, m (τ_360).
    pub tau_360: f64,
    /// The minimum-τ Dubins word (label), when one exists.
    pub word: Option<dubins::Word>,
    /// Whether the target configuration is reachable (η ≥ 0).
    pub reachable: bool,
    /// The reference trajectory.
    pub reference: Reference,
    /// The landing flare the plan ends in, when the guidance flies one
    /// ([`crate::guidance::variant::Additions::landing_flare`]): the reference ends at its
    /// height, short of the target by its float.
    pub flare: Option<crate::model::flare::PlannedFlare>,
}

impl Plan {
    /// An empty plan with room for `samples` reference points.
    pub fn with_capacity(samples: usize) -> Self {
        Self {
            kind: PlanKind::Homing,
            altitude_margin: f64::NAN,
            tau_f: 0.0,
            tau_min: 0.0,
            tau_360: 0.0,
            word: None,
            reachable: false,
            // Room for the final glide's two samples besides what the planners push.
            reference: Reference::with_capacity(samples + 66),
            flare: None,
        }
    }
}

/// Why a plan could not be made with the preferred methods.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFailure {
    /// What each method said.
    pub reasons: Vec<String>,
}

/// Why one planning method gave no reference (typed: nothing is formatted, or allocated, until a
/// caller asks for the reasons). Unboxed on purpose, like `ModifiedDubinsError` itself: boxing
/// would allocate on every failed attempt, and the few hundred bytes move only on failure.
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
enum MethodFailure {
    EnergyManagement(energy_management::LoiterFailure),
    MinimumControlEnergy(crate::planning::min_energy::MinEnergyFailure),
    ModifiedDubins(crate::planning::modified_dubins::ModifiedDubinsError),
    /// τ_min is not a positive finite altitude: no path to compress.
    ShortDubins,
    /// τ_f / τ_min is not a positive finite scale: no least-altitude path to stretch (a τ_f
    /// over (1 + m) τ_min never gets this far: the method is then not in the order).
    StretchedDubins,
}

impl core::fmt::Display for MethodFailure {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            MethodFailure::EnergyManagement(e) => write!(f, "{e}"),
            MethodFailure::MinimumControlEnergy(e) => write!(f, "{e:?}"),
            MethodFailure::ModifiedDubins(e) => write!(f, "{e:?}"),
            MethodFailure::ShortDubins => write!(f, "no least-altitude Dubins path to compress"),
            MethodFailure::StretchedDubins => {
                write!(f, "no least-altitude Dubins path to stretch")
            }
        }
    }
}

/// The hybrid planner. Holds the warm start of the minimum-control-energy solver between calls.
#[derive(Debug, Clone)]
pub struct Planner {
    /// Planning model.
    pub performance: Performance,
    /// Sec. IV thresholds.
    pub thresholds: Thresholds,
    /// Samples per reference.
    pub samples: usize,
    /// Modified Dubins also tries the short-middle CCC branch after the paper's six words
    /// ([`modified_dubins::BankSearchSettings::short_middle_ccc`]; default true).
    pub short_middle_ccc: bool,
    /// Minimum-control-energy plans prefer the winding nearest the target
    /// ([`Preference::StayNearTarget`], falling back on the least-energy one when its reference
    /// does not replay onto the target); false: the least control energy (Sec. III.D–E).
    /// Default true.
    pub stay_near_target: bool,
    /// τ_360 for η (eq. 65) when it is not the planning limit's (e.g. at the full turn rate);
    /// `None` (default): the planning limit's.
    pub margin_tau_360: Option<f64>,
    /// `Some(m)`: for −m ≤ η < 0 with τ_f ≥ (1 − m) τ_min plan [`PlanKind::ShortDubins`]
    /// instead of homing (see
    /// `scaled_dubins_reference`; the guidance's m is [`SHORT_DUBINS_MARGIN`] or
    /// [`SHORT_DUBINS_MARGIN_LATERAL`]). Default `None` (the paper's Sec. IV step 4d).
    pub short_dubins: Option<f64>,
    /// `Some(m)`: when for 0 ≤ η ≤ 5 (below energy management) the preferred method and its
    /// fallback give no reference and τ_f ≤ (1 + m) τ_min, plan [`PlanKind::StretchedDubins`]
    /// (the guidance's m is [`STRETCHED_DUBINS_MARGIN`]). Default `None` (the paper keeps the
    /// last good trajectory, Sec. IV).
    pub stretched_dubins: Option<f64>,
    /// `Some(t)`: every plan but homing and energy management (whose loiter does not end on
    /// the target) ends in `t` seconds of straight glide along the final
    /// heading ([`FinalGlide`]; the guidance's t is
    /// [`crate::planning::final_glide::FINAL_GLIDE_TIME_CONSTANTS`] bank time constants), and
    /// η, τ_min and the word are the path's to the glide's start. Default `None` (the paper's
    /// plans end in their last turn at the target).
    pub final_glide_s: Option<f64>,
    warm_start: Option<Coefficients>,
    solver: MinEnergySolver,
}

impl Planner {
    /// A planner for `performance` with `samples` points per reference.
    pub fn new(performance: Performance, thresholds: Thresholds, samples: usize) -> Self {
        let samples = samples.max(20);
        Self {
            performance,
            thresholds,
            samples,
            short_middle_ccc: true,
            stay_near_target: true,
            margin_tau_360: None,
            short_dubins: None,
            stretched_dubins: None,
            final_glide_s: None,
            warm_start: None,
            solver: {
                let mut solver = MinEnergySolver::new(performance);
                solver.set_continuation(false);
                solver.set_budget(PLANNING_STARTS, 1);
                solver.set_preference(Preference::StayNearTarget);
                // In flight a replan must not allocate, whatever its size.
                solver.reserve_for_flight();
                solver
            },
        }
    }

    /// Forgets the warm start (e.g. after a large jump in state).
    pub fn reset(&mut self) {
        self.warm_start = None;
    }

    /// The height (τ) of the final glide [`Planner::final_glide_s`] asks for, m; 0 without one.
    pub fn final_glide_height(&self) -> f64 {
        self.final_glide_s
            .and_then(|t| FinalGlide::of(&self.performance, t))
            .map_or(0.0, |g| g.height)
    }

    /// The final glide every plan ends in, when [`Planner::final_glide_s`] asks for one and
    /// `tau_f` leaves room for it: the glide and the start and τ_f of the path to its start.
    fn final_glide(&self, start: Config, tau_f: f64) -> Option<(FinalGlide, Config, f64)> {
        let glide = FinalGlide::of(&self.performance, self.final_glide_s?)?;
        let (start, tau_f) = glide.path_start(start, tau_f)?;
        Some((glide, start, tau_f))
    }

    /// The altitude margin of `start` with `tau_f` to lose (Sec. III.C); with
    /// [`Planner::final_glide_s`], that of the path to the final glide's start.
    pub fn margin(&self, start: Config, tau_f: f64) -> crate::Result<dubins::Margin> {
        let (start, tau_f) = self
            .final_glide(start, tau_f)
            .map_or((start, tau_f), |(_, s, t)| (s, t));
        let mut margin = dubins::altitude_margin_for(&self.performance, start, tau_f)?;
        if let Some(t360) = self.margin_tau_360 {
            margin.eta = dubins::altitude_margin(tau_f, margin.tau_min, t360);
            margin.tau_360 = t360;
        }
        Ok(margin)
    }

    /// Minimum-control-energy reference (Sec. III.D–E), warm-started from the previous solution.
    #[allow(clippy::result_large_err)] // see `MethodFailure`
    fn min_control_energy(
        &mut self,
        start: Config,
        tau_f: f64,
        out: &mut Reference,
    ) -> Result<(), MethodFailure> {
        // A new planning density only rebuilds the solver's k(κ) table (in `solve`); its
        // buffers are kept, so replanning does not allocate.
        let problem = MinEnergyProblem {
            start: (start.x, start.y, start.psi),
            tau_f,
            perf: self.performance,
        };
        self.solver.set_preference(if self.stay_near_target {
            Preference::StayNearTarget
        } else {
            Preference::LeastEnergy
        });
        // The solver writes the samples straight into the reference (only on success).
        match self.solver.solve(
            &problem,
            self.warm_start.as_ref(),
            self.samples,
            &mut out.points,
        ) {
            Ok(path) => {
                // The winding nearest the target can be a far less stable law on long offsets,
                // whose sampled reference no longer replays onto the target: then take the
                // least-energy winding (the solver's default) instead.
                let replays = !self.stay_near_target
                    || self
                        .solver
                        .replay(problem.start, &out.points)
                        .is_ok_and(|check| check.reaches_target());
                if replays {
                    self.warm_start = Some(path.coefficients);
                    return Ok(());
                }
                self.solver.set_preference(Preference::LeastEnergy);
                let retry = self
                    .solver
                    .solve(&problem, None, self.samples, &mut out.points);
                self.solver.set_preference(Preference::StayNearTarget);
                let path = retry.map_err(|e| {
                    self.warm_start = None;
                    MethodFailure::MinimumControlEnergy(e)
                })?;
                self.warm_start = Some(path.coefficients);
                Ok(())
            }
            Err(e) => {
                self.warm_start = None;
                Err(MethodFailure::MinimumControlEnergy(e))
            }
        }
    }

    /// Modified Dubins reference (Sec. III.F).
    #[allow(clippy::result_large_err)] // see `MethodFailure`
    fn modified_dubins(
        &self,
        start: Config,
        tau_f: f64,
        out: &mut Reference,
    ) -> Result<(), MethodFailure> {
        let opts = modified_dubins::BankSearchSettings {
            short_middle_ccc: self.short_middle_ccc,
            ..modified_dubins::BankSearchSettings::default()
        };
        let md = modified_dubins::modified_dubins_with(
            &self.performance,
            start,
            Config::ORIGIN,
            tau_f,
            &opts,
        )
        .map_err(MethodFailure::ModifiedDubins)?;
        out.points.clear();
        push_word_path(&self.performance, &md.path, 0.0, self.samples, false, out);
        Ok(())
    }

    /// Plans from `start` (wind-fixed planning frame) at height `height` with `tau_f` = height
    /// to lose into `plan` (buffers reused). Returns `Err` only when no method produced a
    /// reference; `plan` is then left as it was.
    pub fn plan(
        &mut self,
        start: Config,
        height: f64,
        tau_f: f64,
        plan: &mut Plan,
    ) -> Result<(), PlanFailure> {
        let margin = self.margin(start, tau_f).map_err(|e| PlanFailure {
            reasons: vec![e.to_string()],
        })?;
        let mut reasons = Vec::new();
        let planned = self.plan_with(start, height, tau_f, &margin, plan, &mut |method, e| {
            reasons.push(format!("{}: {e}", method.id()))
        });
        if planned {
            Ok(())
        } else {
            Err(PlanFailure { reasons })
        }
    }

    /// [`Planner::plan`] for a caller that only needs to know whether it worked (in-flight
    /// guidance): the same plan, but nothing is formatted, so a failing method does not
    /// allocate.
    pub(crate) fn try_plan(
        &mut self,
        start: Config,
        height: f64,
        tau_f: f64,
        plan: &mut Plan,
    ) -> bool {
        let Ok(margin) = self.margin(start, tau_f) else {
            return false;
        };
        self.plan_with(start, height, tau_f, &margin, plan, &mut |_, _| {})
    }

    /// The minimum-control-energy warm start (the previous solution's constants), for a caller
    /// that tries plans it may not keep and puts it back with [`Planner::set_warm_start`].
    pub(crate) fn warm_start(&self) -> Option<Coefficients> {
        self.warm_start
    }

    /// Puts back a warm start taken with [`Planner::warm_start`].
    pub(crate) fn set_warm_start(&mut self, warm_start: Option<Coefficients>) {
        self.warm_start = warm_start;
    }

    /// The body of [`Planner::plan`]: `failed` hears each method that gave no reference.
    fn plan_with(
        &mut self,
        start: Config,
        height: f64,
        tau_f: f64,
        margin: &dubins::Margin,
        plan: &mut Plan,
        failed: &mut dyn FnMut(PlanKind, &MethodFailure),
    ) -> bool {
        let eta = margin.eta;
        // With a final glide the methods that end on the target plan the path to the glide's
        // start (`margin`, and so η, is already that path's).
        let glide = self.final_glide(start, tau_f);
        let path_tau = glide.map_or(tau_f, |(_, _, t)| t);
        let short = self
            .short_dubins
            .is_some_and(|m| eta < 0.0 && eta >= -m && path_tau >= (1.0 - m) * margin.tau_min);
        let kind = if short {
            PlanKind::ShortDubins
        } else if eta.is_nan() || eta < 0.0 {
            PlanKind::Homing
        } else if eta > self.thresholds.energy_management {
            PlanKind::EnergyManagement
        } else if eta > self.thresholds.min_control_energy {
            PlanKind::MinimumControlEnergy
        } else {
            PlanKind::ModifiedDubins
        };
        // The stretched path is a fallback only where its τ_f is within the margin of τ_min.
        let stretch = self
            .stretched_dubins
            .is_some_and(|m| eta >= 0.0 && path_tau <= (1.0 + m) * margin.tau_min);
        // `kind` is the η-preferred one, never the stretched fallback itself.
        let order: &[PlanKind] = match kind {
            PlanKind::Homing | PlanKind::StretchedDubins => &[PlanKind::Homing],
            PlanKind::ShortDubins => &[PlanKind::ShortDubins, PlanKind::Homing],
            PlanKind::EnergyManagement => {
                &[PlanKind::EnergyManagement, PlanKind::MinimumControlEnergy]
            }
            PlanKind::MinimumControlEnergy => &[
                PlanKind::MinimumControlEnergy,
                PlanKind::ModifiedDubins,
                PlanKind::StretchedDubins,
            ],
            PlanKind::ModifiedDubins => &[
                PlanKind::ModifiedDubins,
                PlanKind::MinimumControlEnergy,
                PlanKind::StretchedDubins,
            ],
        };
        for &method in order {
            if method == PlanKind::StretchedDubins && !stretch {
                continue;
            }
            // Homing goes straight at the target, and energy management's loiter ends where
            // the next plan takes over, not at the target: neither ends in the glide.
            let method_glide =
                glide.filter(|_| !matches!(method, PlanKind::Homing | PlanKind::EnergyManagement));
            let (from, to_lose) = method_glide.map_or((start, tau_f), |(_, s, t)| (s, t));
            let outcome = match method {
                PlanKind::Homing => {
                    homing_reference(
                        &self.performance,
                        from,
                        to_lose,
                        self.samples,
                        &mut plan.reference,
                    );
                    Ok(())
                }
                PlanKind::EnergyManagement => energy_management::plan(
                    &self.performance,
                    from,
                    to_lose,
                    self.samples,
                    &mut plan.reference,
                )
                .map_err(MethodFailure::EnergyManagement),
                PlanKind::MinimumControlEnergy => {
                    self.min_control_energy(from, to_lose, &mut plan.reference)
                }
                PlanKind::ModifiedDubins => {
                    self.modified_dubins(from, to_lose, &mut plan.reference)
                }
                PlanKind::ShortDubins => scaled_dubins_reference(
                    &self.performance,
                    margin,
                    to_lose,
                    self.samples,
                    &mut plan.reference,
                )
                .map_err(|()| MethodFailure::ShortDubins),
                PlanKind::StretchedDubins => scaled_dubins_reference(
                    &self.performance,
                    margin,
                    to_lose,
                    self.samples,
                    &mut plan.reference,
                )
                .map_err(|()| MethodFailure::StretchedDubins),
            };
            match outcome {
                Ok(()) => {
                    if let Some((g, _, _)) = method_glide {
                        g.append_to(&mut plan.reference, tau_f);
                    }
                    plan.kind = method;
                    plan.altitude_margin = eta;
                    plan.tau_f = tau_f;
                    plan.tau_min = margin.tau_min;
                    plan.tau_360 = margin.tau_360;
                    plan.word = Some(margin.word);
                    plan.reachable = eta >= 0.0;
                    plan.reference.start_height = height;
                    return true;
                }
                Err(reason) => failed(method, &reason),
            }
        }
        false
    }
}

/// The short and stretched Dubins references ([`PlanKind::ShortDubins`],
/// [`PlanKind::StretchedDubins`]): the least-altitude Dubins path of `margin` (the word that
/// attains τ_min, at the planning limit, eq. 63), sampled as modified Dubins samples its path,
/// with every τ scaled by τ_f / τ_min so that the path ends at the target at τ_f, the altitude
/// there is. The reference then asks for a glide flatter (short: at most 1 / (1 − m), m the
/// window) or steeper (stretched: at most 1 + m) than the planning model's by that factor: the
/// along-track control (eq. 104) takes brake off or adds it to make it good. What it cannot
/// builds up as along-track error from the first second (the scaling is spread over the whole
/// path), which the replans (10 m threshold) take up; what is left at the end lands the canopy
/// short (long) along the path, in or before (after) its last turn onto the final heading
/// (every word ends with that turn). Fails (`Err(())`: the planner then homes, or keeps its
/// last plan) when the scale is not a positive finite number; `out` is then left as it was.
fn scaled_dubins_reference(
    perf: &Performance,
    margin: &dubins::Margin,
    tau_f: f64,
    samples: usize,
    out: &mut Reference,
) -> Result<(), ()> {
    let scale = tau_f / margin.tau_min;
    if !(scale.is_finite() && scale > 0.0) {
        return Err(());
    }
    out.points.clear();
    push_word_path(perf, &margin.path, 0.0, samples, false, out);
    for point in out.points.iter_mut() {
        point.tau *= scale;
    }
    Ok(())
}

/// Homing reference: straight toward the target in the wind-fixed frame, the best one can do when
/// the target configuration is out of reach (η < 0): it minimises the miss distance.
pub(crate) fn homing_reference(
    perf: &Performance,
    start: Config,
    tau_f: f64,
    samples: usize,
    out: &mut Reference,
) {
    out.points.clear();
    let dx = -start.x;
    let dy = -start.y;
    let dist = libm::hypot(dx, dy);
    let psi = if dist > 0.0 {
        libm::atan2(dy, dx)
    } else {
        start.psi
    };
    // Keep the heading continuous with the start (unwrapped), as every other planner does.
    let psi = start.psi + crate::frames::wrap_pi(psi - start.psi);
    let (ux, uy) = (libm::cos(psi), libm::sin(psi));
    let n = samples.max(2);
    for i in 0..n {
        let tau = tau_f * i as f64 / (n - 1) as f64;
        let s = tau / perf.glide_slope;
        out.points.push(ReferencePoint {
            tau,
            x: start.x + ux * s,
            y: start.y + uy * s,
            psi,
            curvature: 0.0,
            bank: 0.0,
        });
    }
}

#[cfg(test)]
mod tests;
