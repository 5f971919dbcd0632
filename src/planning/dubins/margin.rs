//! The least-τ word (eqs. 63–64), τ_360 and the altitude margin η (eqs. 65–66), and the
//! free-heading approach.

use super::setup::Setup;
use super::words::{Config, Word, WordPath};
use super::{check_word_parameters, wrap_angle};
use crate::error::{check_finite, invalid, Result};
use crate::frames::TWO_PI;
use crate::model::canopy::Performance;

impl Setup {
    /// The word of least τ on radius `r` (ties go to the earlier word of [`Word::ALL`]): the
    /// full scan of [`Setup::word_set`]. A search that skipped words by cheap lower bounds of
    /// their τ was tried and measured slower (`benches/dubins.rs`: 86 against 59 µs per 256
    /// configurations): evaluating words one at a time behind data-dependent branches keeps the
    /// CPU from overlapping the libm calls, which the back-to-back scan lets it do.
    #[inline]
    pub fn least_tau_path(&self, r: f64, turn_slope: f64, glide_slope: f64) -> WordPath {
        self.word_set(r, turn_slope, glide_slope).least_tau()
    }
}

/// The word of least τ among those that exist (τ_min, eq. 63). RSR always exists, so there is
/// always one. Ties go to the earlier word of [`Word::ALL`]. Bit for bit the result of
/// [`least_tau`] over [`all_words`](super::all_words), faster ([`Setup::least_tau_path`] skips words that cannot
/// win).
#[inline]
pub fn min_altitude_path(
    start: Config,
    goal: Config,
    radius: f64,
    turn_slope: f64,
    glide_slope: f64,
) -> Result<WordPath> {
    check_word_parameters(radius, turn_slope, glide_slope)?;
    Ok(Setup::new(start, goal)?.least_tau_path(radius, turn_slope, glide_slope))
}

/// The word of least τ in `words`.
pub fn least_tau(words: &[Option<WordPath>]) -> Option<WordPath> {
    let mut best: Option<WordPath> = None;
    for w in words.iter().flatten() {
        if best.is_none_or(|b| w.tau < b.tau) {
            best = Some(*w);
        }
    }
    best
}

/// The word of least horizontal length in `words` (the classical Dubins shortest path).
pub fn least_length(words: &[Option<WordPath>]) -> Option<WordPath> {
    let mut best: Option<WordPath> = None;
    for w in words.iter().flatten() {
        if best.is_none_or(|b| w.length() < b.length()) {
            best = Some(*w);
        }
    }
    best
}

/// Checks a bank angle σ for planning: finite, in (0, 89°].
pub(super) fn check_bank(bank: f64) -> Result<()> {
    let limit = crate::frames::deg_to_rad(89.0);
    if !(bank.is_finite() && bank > 0.0 && bank <= limit) {
        return Err(invalid(
            "dubins.bank",
            format!("must be a finite angle in (0, 89°] (radians), got {bank}"),
        ));
    }
    Ok(())
}

/// The least-τ word at bank σ for a canopy (see [`all_words_for`](super::all_words_for)).
pub fn min_altitude_path_for(
    perf: &Performance,
    bank: f64,
    start: Config,
    goal: Config,
) -> Result<WordPath> {
    check_bank(bank)?;
    min_altitude_path(
        start,
        goal,
        perf.radius(bank),
        perf.turn_slope(bank),
        perf.glide_slope,
    )
}

/// τ_360 = 2π r k_T: altitude lost in one full turn on radius r at turn slope k_T (Sec. III.C).
#[inline]
pub fn tau_360(radius: f64, turn_slope: f64) -> f64 {
    TWO_PI * radius * turn_slope
}

/// Altitude margin η = (τ_f − τ_min) / τ_360 (eq. 65); η ≥ 0 is the necessary condition (66).
#[inline]
pub fn altitude_margin(tau_f: f64, tau_min: f64, tau_360: f64) -> f64 {
    (tau_f - tau_min) / tau_360
}

/// The altitude margin of a start configuration and its ingredients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margin {
    /// η (eq. 65).
    pub eta: f64,
    /// τ_min (eq. 63), m.
    pub tau_min: f64,
    /// τ_360 at the planning limit, m.
    pub tau_360: f64,
    /// The word that attains τ_min.
    pub word: Word,
    /// That word's path.
    pub path: WordPath,
}

/// η for reaching the goal (0, 0, 0) from `start` with altitude `tau_f` to lose, at the planning
/// limit (σ = `perf.max_bank`, r = `perf.min_radius`).
pub fn altitude_margin_for(perf: &Performance, start: Config, tau_f: f64) -> Result<Margin> {
    check_finite("dubins.tau_f", tau_f)?;
    let k_t = perf.turn_slope(perf.max_bank);
    let path = min_altitude_path(
        start,
        Config::ORIGIN,
        perf.min_radius,
        k_t,
        perf.glide_slope,
    )?;
    let t360 = tau_360(perf.min_radius, k_t);
    Ok(Margin {
        eta: altitude_margin(tau_f, path.tau, t360),
        tau_min: path.tau,
        tau_360: t360,
        word: path.word,
        path,
    })
}

/// The final heading of the turn-then-straight path (LS or RS) that reaches the origin *point*
/// from `start` for the least τ, on turn radius `radius` with turn slope k_T and glide slope k_G:
/// with the final heading free, this is the word the minimum-altitude path reduces to (the last
/// arc of its CSC word vanishes). `None` when the origin lies inside either turn circle (the
/// best heading-free path may then be a CC word) or for non-finite input.
///
/// Geometry: the exit point of a right turn on centre c is c + r(sin φ, −cos φ) with heading φ,
/// so the origin's offset from c is R(φ)(L, −r), L = √(D² − r²): φ = arg(−c) + atan2(r, L);
/// for a left turn φ = arg(−c) − atan2(r, L).
pub fn free_heading_approach(
    start: Config,
    radius: f64,
    turn_slope: f64,
    glide_slope: f64,
) -> Option<f64> {
    let usable = start.x.is_finite() && start.y.is_finite() && start.psi.is_finite();
    if !usable || !radius.is_finite() || radius <= 0.0 {
        return None;
    }
    let (s, c) = libm::sincos(start.psi);
    let mut best: Option<(f64, f64)> = None; // (τ, heading)
    for right in [true, false] {
        let side = if right { 1.0 } else { -1.0 };
        // Turn centre, and the origin's offset from it.
        let (cx, cy) = (start.x - side * radius * s, start.y + side * radius * c);
        let (vx, vy) = (-cx, -cy);
        let d2 = vx * vx + vy * vy;
        if d2 < radius * radius {
            // Inside a turn circle the best heading-free path may be a CC word: not this.
            return None;
        }
        let tangent = libm::sqrt(d2 - radius * radius);
        let heading = libm::atan2(vy, vx) + side * libm::atan2(radius, tangent);
        let turn = wrap_angle(side * (heading - start.psi));
        let tau = radius * turn_slope * turn + glide_slope * tangent;
        if best.is_none_or(|(t, _)| tau < t) {
            best = Some((tau, heading));
        }
    }
    best.map(|(_, heading)| heading)
}
