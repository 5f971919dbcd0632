//! Dubins paths with altitude as the cost (paper Sec. III.B–C, eqs. 63–66 and 78–97).
//!
//! The six words RSR, LSL, RSL, LSR, RLR and LRL of maximum-rate turns and straight lines join a
//! start configuration (x0, y0, ψ0) to a goal (xf, yf, ψf). The paper's closed forms contain
//! printing errors; this module uses the corrected set of `shared/notes/dubins.md` (errata
//! E1–E12): every inverse tangent is `atan2`, every angle is wrapped with [`wrap_angle`] (W), and
//! the costs sum the wrapped segments.
//!
//! Conventions are the paper's: ψ is measured from x toward y, y is 90° clockwise of x, and a
//! right turn R (eq. 82) *increases* ψ. For CSC words `Segments::p` is a length (m); for CCC
//! words it is the middle turn angle (rad).
//!
//! The cost is τ, the altitude lost (eq. 23): a turn at bank σ descends k_T = k_G / cos σ metres
//! per metre flown (eq. 18, erratum E11), a straight segment k_G = D/L. With k_T ≠ k_G the word
//! that loses least altitude is not always the shortest one, so words are compared by τ.
//!
//! Everything here is allocation-free except [`WordPath::sample`], which returns a new vector
//! (use [`WordPath::sample_into`] in loops).
//!
//! ## Speed
//! The cost is set by libm (all transcendental math goes through it, for determinism) and by
//! how well the CPU overlaps its calls, which are independent of each other:
//! - [`Setup`] (once per start/goal pair) works in the start's heading frame: 2 `sincos` (ψ0
//!   and the heading change), no `atan2` (the paper's line-of-sight angle Γ is not needed).
//! - [`Setup::word_set`] (all six words, compact [`WordSet`]): 4 `atan2` (RSR/RLR and LSL/LRL
//!   share the direction between their outer centres; each mixed word's two inverse tangents
//!   are one `atan2` of a product), 4 `sqrt`, and 1 `acos` per CCC word that exists (none when
//!   the outer centres are more than 4r apart). All of them are issued back to back before the
//!   arithmetic that uses them; [`crate::frames::atan2`] is libm's `atan2` bit for bit without
//!   its quadrant branches. The heading change is kept in (−π, π], so that every wrap is one
//!   branch-free ±2π step.
//! - [`Setup::least_tau_path`] (what [`min_altitude_path`] and [`altitude_margin_for`] ask) is
//!   the same full scan: skipping words by lower bounds of their τ measured slower.
//!
//! Validation happens once at the public entry points ([`word_set`], [`all_words`],
//! [`min_altitude_path`], [`Setup::new`]); the `Setup` methods do none.

mod costs;
mod margin;
mod setup;
#[cfg(test)]
mod tests;
mod words;

pub use costs::WordSet;
pub use margin::{
    altitude_margin, altitude_margin_for, free_heading_approach, least_length, least_tau,
    min_altitude_path, min_altitude_path_for, tau_360, Margin,
};
pub use setup::Setup;
pub use words::{
    apply_segment, straight, turn_left, turn_right, Config, Sample, SegmentKind, Segments, Word,
    WordPath,
};

use crate::error::{invalid, Result};
use crate::frames::TWO_PI;
use crate::model::canopy::Performance;
use margin::check_bank;

/// Wrapped angles closer than this below 2π are snapped to 0 (notes: avoids spurious 2πr loops).
pub const WRAP_SNAP: f64 = 5e-7;

/// A tangent CSC word (p = 0) is accepted while p² ≥ −`TANGENT_TOLERANCE`·r².
pub const TANGENT_TOLERANCE: f64 = 1e-9;

/// RSR/LSL with a straight shorter than `ON_CIRCLE_TOLERANCE`·r whose general formula loops are
/// replaced by the single arc (the goal lies on the start circle).
pub const ON_CIRCLE_TOLERANCE: f64 = 1e-6;

/// CCC words whose cosine argument exceeds 1 by at most this are clamped rather than rejected.
pub const CCC_CLAMP_TOLERANCE: f64 = 1e-9;

/// W(a): `a` wrapped to [0, 2π), with values within [`WRAP_SNAP`] below 2π snapped to 0.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    if (-TWO_PI..2.0 * TWO_PI).contains(&a) {
        // floor(a/2π) ∈ {−1, 0, 1} here (or one more where a/2π rounds up to an integer, which
        // both forms snap to 0): the same bits without the division and `floor`; `+ 0.0` turns
        // −0 into +0 as a − 2π·floor(a/2π) does.
        return snap_below_two_pi(shift_once(a) + 0.0);
    }
    let w = a - TWO_PI * libm::floor(a / TWO_PI);
    // NaN passes through (so invalid input stays visible); rounding below 0 or just under 2π → 0.
    if w.is_nan() || (0.0..=TWO_PI - WRAP_SNAP).contains(&w) {
        w
    } else {
        0.0
    }
}

/// `w + 2π` below 0, `w − 2π` at or above 2π, else `w` (−0 and NaN unchanged), without a
/// branch: the angles wrapped inside the synthesis are random, so a branch would mispredict
/// about half the time. Subtracting ∓2π rounds exactly as adding/subtracting 2π does.
#[inline(always)]
fn shift_once(w: f64) -> f64 {
    let below = 0u64.wrapping_sub(u64::from(w < 0.0));
    let above = 0u64.wrapping_sub(u64::from(w >= TWO_PI));
    w - f64::from_bits((below & (-TWO_PI).to_bits()) | (above & TWO_PI.to_bits()))
}

/// +0 for w in (2π − [`WRAP_SNAP`], ∞), else `w` (NaN unchanged), without a branch.
#[inline(always)]
fn snap_below_two_pi(w: f64) -> f64 {
    let snap = 0u64.wrapping_sub(u64::from(w > TWO_PI - WRAP_SNAP));
    f64::from_bits(w.to_bits() & !snap)
}

/// W(a) for a ∈ [−2π, 4π), one branch-free ±2π step: every wrap of the six words but the last
/// turn of a CCC word, whose arguments are sums of angles in (−π, π] and [0, 2π) chosen to stay
/// inside it (out of it, or NaN, falls back to [`wrap_angle`]).
#[inline(always)]
fn wrap_once(a: f64) -> f64 {
    let w = shift_once(a);
    if !(0.0..TWO_PI).contains(&w) {
        return wrap_far(a);
    }
    snap_below_two_pi(w)
}

/// W(a) for a ∈ [−4π, 6π), two branch-free ±2π steps: the last turn of a CCC word, p − t ∓ β,
/// reaches below −2π when the middle turn p is short (the modified-Dubins search's
/// short-middle branch, or a long middle snapped to 0). The same bits as [`wrap_once`] wherever
/// one step suffices.
#[inline(always)]
fn wrap_twice(a: f64) -> f64 {
    let w = shift_once(shift_once(a));
    if !(0.0..TWO_PI).contains(&w) {
        return wrap_far(a);
    }
    snap_below_two_pi(w)
}

/// [`wrap_angle`] out of line, for the rare fallback of [`wrap_once`] (keeps the inlined
/// synthesis small).
#[cold]
#[inline(never)]
fn wrap_far(a: f64) -> f64 {
    wrap_angle(a)
}

/// Validates a radius and the two slopes.
#[inline]
fn check_word_parameters(radius: f64, turn_slope: f64, glide_slope: f64) -> Result<()> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if ok(radius) && ok(turn_slope) && ok(glide_slope) {
        return Ok(());
    }
    word_parameter_error(radius, turn_slope, glide_slope)
}

/// The error of [`check_word_parameters`].
#[cold]
#[inline(never)]
fn word_parameter_error(radius: f64, turn_slope: f64, glide_slope: f64) -> Result<()> {
    for (field, value) in [
        ("dubins.radius", radius),
        ("dubins.turn_slope", turn_slope),
        ("dubins.glide_slope", glide_slope),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(invalid(
                field,
                format!("must be a finite number greater than 0, got {value}"),
            ));
        }
    }
    Ok(())
}

/// One word from `start` to `goal` on radius `radius` with turn slope k_T and glide slope k_G;
/// `Ok(None)` when the word does not exist.
pub fn word_path(
    word: Word,
    start: Config,
    goal: Config,
    radius: f64,
    turn_slope: f64,
    glide_slope: f64,
) -> Result<Option<WordPath>> {
    check_word_parameters(radius, turn_slope, glide_slope)?;
    Ok(Setup::new(start, goal)?.word_path(word, radius, turn_slope, glide_slope))
}

/// All six words in the compact form of [`WordSet`]: the fast core (validation is a handful of
/// comparisons; nothing allocates).
#[inline]
pub fn word_set(
    start: Config,
    goal: Config,
    radius: f64,
    turn_slope: f64,
    glide_slope: f64,
) -> Result<WordSet> {
    check_word_parameters(radius, turn_slope, glide_slope)?;
    Ok(Setup::new(start, goal)?.word_set(radius, turn_slope, glide_slope))
}

/// All six words (indexed by [`Word::index`]); `None` for words that do not exist.
/// Allocation-free ([`word_set`] is the same without expanding into six [`WordPath`]s).
#[inline]
pub fn all_words(
    start: Config,
    goal: Config,
    radius: f64,
    turn_slope: f64,
    glide_slope: f64,
) -> Result<[Option<WordPath>; 6]> {
    check_word_parameters(radius, turn_slope, glide_slope)?;
    Ok(Setup::new(start, goal)?.all_words(radius, turn_slope, glide_slope))
}

/// All six words at bank σ for a canopy: r = `perf.radius(σ)`, k_T = `perf.turn_slope(σ)`,
/// k_G = `perf.glide_slope`.
pub fn all_words_for(
    perf: &Performance,
    bank: f64,
    start: Config,
    goal: Config,
) -> Result<[Option<WordPath>; 6]> {
    check_bank(bank)?;
    all_words(
        start,
        goal,
        perf.radius(bank),
        perf.turn_slope(bank),
        perf.glide_slope,
    )
}
