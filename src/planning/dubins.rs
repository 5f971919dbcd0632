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

use crate::error::{check_finite, invalid, Result};
use crate::frames::TWO_PI;
use crate::model::canopy::Performance;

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

/// One of the six Dubins words (Sec. III.B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Word {
    /// Right turn, straight, right turn.
    Rsr,
    /// Left turn, straight, left turn.
    Lsl,
    /// Right turn, straight, left turn.
    Rsl,
    /// Left turn, straight, right turn.
    Lsr,
    /// Right turn, left turn, right turn.
    Rlr,
    /// Left turn, right turn, left turn.
    Lrl,
}

/// The kind of one segment of a word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    /// Right turn R (eq. 82): ψ increases.
    Right,
    /// Left turn L (eq. 83): ψ decreases.
    Left,
    /// Straight line S (eq. 84).
    Straight,
}

impl SegmentKind {
    /// Sign of the curvature: +1 right, −1 left, 0 straight.
    #[inline]
    pub fn curvature_sign(self) -> f64 {
        match self {
            SegmentKind::Right => 1.0,
            SegmentKind::Left => -1.0,
            SegmentKind::Straight => 0.0,
        }
    }
}

impl Word {
    /// All six words; [`all_words`] returns its results in this order ([`Word::index`]).
    pub const ALL: [Word; 6] = [
        Word::Rsr,
        Word::Lsl,
        Word::Rsl,
        Word::Lsr,
        Word::Rlr,
        Word::Lrl,
    ];

    /// Position of the word in [`Word::ALL`].
    #[inline]
    pub fn index(self) -> usize {
        match self {
            Word::Rsr => 0,
            Word::Lsl => 1,
            Word::Rsl => 2,
            Word::Lsr => 3,
            Word::Rlr => 4,
            Word::Lrl => 5,
        }
    }

    /// Upper-case label, e.g. `"RSL"`.
    pub fn label(self) -> &'static str {
        match self {
            Word::Rsr => "RSR",
            Word::Lsl => "LSL",
            Word::Rsl => "RSL",
            Word::Lsr => "LSR",
            Word::Rlr => "RLR",
            Word::Lrl => "LRL",
        }
    }

    /// Looks a word up by its label (case-insensitive).
    pub fn from_label(label: &str) -> Result<Word> {
        Word::ALL
            .into_iter()
            .find(|w| w.label().eq_ignore_ascii_case(label))
            .ok_or_else(|| {
                invalid(
                    "dubins.word",
                    format!("unknown word {label:?}; known: RSR, LSL, RSL, LSR, RLR, LRL"),
                )
            })
    }

    /// True for RLR and LRL (three turns; `p` is an angle).
    #[inline]
    pub fn is_ccc(self) -> bool {
        matches!(self, Word::Rlr | Word::Lrl)
    }

    /// The word with every turn reversed (its mirror image about the x axis).
    pub fn mirrored(self) -> Word {
        match self {
            Word::Rsr => Word::Lsl,
            Word::Lsl => Word::Rsr,
            Word::Rsl => Word::Lsr,
            Word::Lsr => Word::Rsl,
            Word::Rlr => Word::Lrl,
            Word::Lrl => Word::Rlr,
        }
    }

    /// The kinds of the three segments.
    pub fn kinds(self) -> [SegmentKind; 3] {
        use SegmentKind::{Left as L, Right as R, Straight as S};
        match self {
            Word::Rsr => [R, S, R],
            Word::Lsl => [L, S, L],
            Word::Rsl => [R, S, L],
            Word::Lsr => [L, S, R],
            Word::Rlr => [R, L, R],
            Word::Lrl => [L, R, L],
        }
    }
}

impl core::fmt::Display for Word {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.label())
    }
}

/// A configuration: position (m) and heading ψ (rad, from x toward y).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Config {
    /// x, m.
    pub x: f64,
    /// y, m (90° clockwise of x).
    pub y: f64,
    /// Heading ψ, radians from x toward y.
    pub psi: f64,
}

impl Config {
    /// The planning goal (0, 0, 0): the target, approached along +x.
    pub const ORIGIN: Config = Config {
        x: 0.0,
        y: 0.0,
        psi: 0.0,
    };

    /// A configuration from its three numbers.
    #[inline]
    pub const fn new(x: f64, y: f64, psi: f64) -> Config {
        Config { x, y, psi }
    }

    /// Checks that all three numbers are finite; `field` names the configuration in the error.
    #[inline]
    pub fn validate(&self, field: &str) -> Result<()> {
        if self.x.is_finite() && self.y.is_finite() && self.psi.is_finite() {
            return Ok(());
        }
        self.invalid_field(field)
    }

    /// The error of [`Config::validate`] (names are formatted only on failure).
    #[cold]
    #[inline(never)]
    fn invalid_field(&self, field: &str) -> Result<()> {
        for (name, value) in [("x", self.x), ("y", self.y), ("psi", self.psi)] {
            if !value.is_finite() {
                check_finite(&format!("{field}.{name}"), value)?;
            }
        }
        Ok(())
    }

    /// Horizontal distance to `other`, m.
    #[inline]
    pub fn distance(&self, other: &Config) -> f64 {
        libm::hypot(other.x - self.x, other.y - self.y)
    }
}

/// R_ν (eq. 82): right turn through ν ≥ 0 on radius r.
#[inline]
pub fn turn_right(c: Config, nu: f64, r: f64) -> Config {
    let (s1, c1) = libm::sincos(c.psi);
    let (s2, c2) = libm::sincos(c.psi + nu);
    Config {
        x: c.x + r * s2 - r * s1,
        y: c.y - r * c2 + r * c1,
        psi: c.psi + nu,
    }
}

/// L_ν (eq. 83): left turn through ν ≥ 0 on radius r.
#[inline]
pub fn turn_left(c: Config, nu: f64, r: f64) -> Config {
    let (s1, c1) = libm::sincos(c.psi);
    let (s2, c2) = libm::sincos(c.psi - nu);
    Config {
        x: c.x - r * s2 + r * s1,
        y: c.y + r * c2 - r * c1,
        psi: c.psi - nu,
    }
}

/// S_ν (eq. 84): straight line of length ν.
#[inline]
pub fn straight(c: Config, nu: f64) -> Config {
    let (s, co) = libm::sincos(c.psi);
    Config {
        x: c.x + nu * co,
        y: c.y + nu * s,
        psi: c.psi,
    }
}

/// Applies one segment of `kind`: `amount` is an angle for turns and a length for straights.
#[inline]
pub fn apply_segment(c: Config, kind: SegmentKind, amount: f64, r: f64) -> Config {
    match kind {
        SegmentKind::Right => turn_right(c, amount, r),
        SegmentKind::Left => turn_left(c, amount, r),
        SegmentKind::Straight => straight(c, amount),
    }
}

/// The three segment parameters of a word (Fig. 3): `t`, `q` are turn angles (rad) in [0, 2π);
/// `p` is the straight length (m) of a CSC word or the middle turn angle (rad) of a CCC word.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Segments {
    /// First turn angle, rad.
    pub t: f64,
    /// Straight length (CSC, m) or middle turn angle (CCC, rad).
    pub p: f64,
    /// Last turn angle, rad.
    pub q: f64,
}

impl Segments {
    /// Horizontal length of the word on radius `r`, m.
    #[inline]
    pub fn length(&self, word: Word, r: f64) -> f64 {
        if word.is_ccc() {
            r * (self.t + self.p + self.q)
        } else {
            r * (self.t + self.q) + self.p
        }
    }

    /// τ, the altitude lost along the word (corrected eqs. 87–97, errata E7, E11, E12):
    /// CSC τ = r k_T (t + q) + k_G p, CCC τ = r k_T (t + p + q).
    #[inline(always)]
    pub fn tau(&self, word: Word, r: f64, turn_slope: f64, glide_slope: f64) -> f64 {
        if word.is_ccc() {
            r * turn_slope * (self.t + self.p + self.q)
        } else {
            r * turn_slope * (self.t + self.q) + glide_slope * self.p
        }
    }

    /// The amounts of the three segments in the units [`apply_segment`] takes.
    #[inline]
    pub fn amounts(&self) -> [f64; 3] {
        [self.t, self.p, self.q]
    }
}

/// The radius-independent set-up of a start/goal pair (corrected eqs. 78–81, errata E1–E2),
/// in the start's heading frame: the start at the origin heading 0, the goal at (X, Y) with
/// heading β ≡ ψf − ψ0 (in (−π, π]). The paper rotates by the line-of-sight angle Γ instead (λ = W(ψ0 − Γ),
/// μ = W(ψf − Γ)); every formula below is its formula at λ = 0, μ = β with the goal's offset
/// across the line of sight added, the same geometry without the `atan2` of Γ. Build it once and
/// evaluate any word at any radius with [`Setup::segments`] (the modified-Dubins iteration does
/// exactly that).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    /// Start configuration.
    pub start: Config,
    /// Goal configuration.
    pub goal: Config,
    /// The goal's position in the start's heading frame, m (X ahead, Y to the right).
    pub goal_x: f64,
    /// See [`Setup::goal_x`].
    pub goal_y: f64,
    /// Heading change β = ψf − ψ0 wrapped to (−π, π], rad.
    pub heading_change: f64,
    sin_b: f64,
    cos_b: f64,
}

impl Setup {
    /// Validates both configurations (finite) and computes the set-up.
    #[inline(always)]
    pub fn new(start: Config, goal: Config) -> Result<Setup> {
        start.validate("start")?;
        goal.validate("goal")?;
        Ok(Setup::new_unchecked(start, goal))
    }

    /// The set-up of finite configurations (not checked: non-finite input gives NaN results, no
    /// panic).
    #[inline(always)]
    pub fn new_unchecked(start: Config, goal: Config) -> Setup {
        let dx = goal.x - start.x;
        let dy = goal.y - start.y;
        let (sin_0, cos_0) = libm::sincos(start.psi);
        // In (−π, π], so that every angle sum of the six words stays within one 2π step.
        let heading_change = wrap_angle(goal.psi - start.psi);
        let above = 0u64.wrapping_sub(u64::from(heading_change > core::f64::consts::PI));
        let heading_change = heading_change - f64::from_bits(above & TWO_PI.to_bits());
        let (sin_b, cos_b) = libm::sincos(heading_change);
        Setup {
            start,
            goal,
            goal_x: cos_0 * dx + sin_0 * dy,
            goal_y: cos_0 * dy - sin_0 * dx,
            heading_change,
            sin_b,
            cos_b,
        }
    }

    /// The vector (b, a) between the two right-turn centres (RSR, RLR): its direction is the
    /// straight's heading θ of RSR.
    #[inline(always)]
    fn right_centres(&self, r: f64) -> (f64, f64) {
        (
            self.goal_y + r * (self.cos_b - 1.0),
            self.goal_x - r * self.sin_b,
        )
    }

    /// As [`Setup::right_centres`] for the two left-turn centres (LSL, LRL).
    #[inline(always)]
    fn left_centres(&self, r: f64) -> (f64, f64) {
        (
            self.goal_y + r * (1.0 - self.cos_b),
            self.goal_x + r * self.sin_b,
        )
    }

    /// Right start centre to left goal centre (RSL).
    #[inline(always)]
    fn right_left_centres(&self, r: f64) -> (f64, f64) {
        (
            self.goal_y - r * (1.0 + self.cos_b),
            self.goal_x + r * self.sin_b,
        )
    }

    /// Left start centre to right goal centre (LSR).
    #[inline(always)]
    fn left_right_centres(&self, r: f64) -> (f64, f64) {
        (
            self.goal_y + r * (1.0 + self.cos_b),
            self.goal_x - r * self.sin_b,
        )
    }

    /// The turn-centre geometry on radius `r` shared by the six words (no transcendental call;
    /// the square roots of the mixed words' p²).
    #[inline(always)]
    fn centres(&self, r: f64) -> Centres {
        let (ar, br) = self.right_centres(r);
        let (al, bl) = self.left_centres(r);
        let (a_rl, b_rl) = self.right_left_centres(r);
        let (a_lr, b_lr) = self.left_right_centres(r);
        Centres {
            ar,
            br,
            d2r: ar * ar + br * br,
            al,
            bl,
            d2l: al * al + bl * bl,
            a_rl,
            b_rl,
            p_rl: mixed_straight(a_rl, b_rl, r),
            a_lr,
            b_lr,
            p_lr: mixed_straight(a_lr, b_lr, r),
        }
    }

    /// The segments of `word` on radius `r` (> 0), or `None` when the word does not exist.
    #[inline]
    pub fn segments(&self, word: Word, r: f64) -> Option<Segments> {
        match word {
            Word::Rsr => {
                let (a, b) = self.right_centres(r);
                Some(self.rsr_from(libm::sqrt(a * a + b * b), crate::frames::atan2(a, b), r))
            }
            Word::Lsl => {
                let (a, b) = self.left_centres(r);
                Some(self.lsl_from(libm::sqrt(a * a + b * b), crate::frames::atan2(a, b), r))
            }
            Word::Rsl => {
                let (a, b) = self.right_left_centres(r);
                Some(self.rsl_from(a, b, mixed_straight(a, b, r)?, r))
            }
            Word::Lsr => {
                let (a, b) = self.left_right_centres(r);
                Some(self.lsr_from(a, b, mixed_straight(a, b, r)?, r))
            }
            Word::Rlr => self.rlr(r, true),
            Word::Lrl => self.lrl(r, true),
        }
    }

    /// RSR (eq. 90, errata E5–E6) from the right-centre distance p and direction θ: always
    /// exists.
    #[inline(always)]
    fn rsr_from(&self, p: f64, theta: f64, r: f64) -> Segments {
        let general = Segments {
            t: wrap_once(theta),
            p,
            q: wrap_once(self.heading_change - theta),
        };
        on_circle(general, || wrap_once(self.heading_change), r)
    }

    /// LSL (eq. 92) from the left-centre distance p and direction θ: always exists.
    #[inline(always)]
    fn lsl_from(&self, p: f64, theta: f64, r: f64) -> Segments {
        let general = Segments {
            t: wrap_once(-theta),
            p,
            q: wrap_once(theta - self.heading_change),
        };
        on_circle(general, || wrap_once(-self.heading_change), r)
    }

    /// RSL (eq. 86, erratum E3) from the vector (b, a) between its centres and its straight
    /// length p (it exists while the centres are at least 2r apart).
    #[inline(always)]
    fn rsl_from(&self, a: f64, b: f64, p: f64, r: f64) -> Segments {
        self.rsl_with(rsl_heading(a, b, p, r), p)
    }

    /// RSL from its straight's heading θ and length p.
    #[inline(always)]
    fn rsl_with(&self, theta: f64, p: f64) -> Segments {
        Segments {
            t: wrap_once(theta),
            p,
            q: wrap_once(theta - self.heading_change),
        }
    }

    /// LSR (eq. 88, erratum E4), as [`Setup::rsl_from`].
    #[inline(always)]
    fn lsr_from(&self, a: f64, b: f64, p: f64, r: f64) -> Segments {
        self.lsr_with(lsr_heading(a, b, p, r), p)
    }

    /// LSR from its straight's heading θ and length p.
    #[inline(always)]
    fn lsr_with(&self, theta: f64, p: f64) -> Segments {
        Segments {
            t: wrap_once(-theta),
            p,
            q: wrap_once(self.heading_change - theta),
        }
    }

    /// LRL (eq. 94, erratum E8): exists while the left centres are at most 4r apart.
    #[inline]
    fn lrl(&self, r: f64, long: bool) -> Option<Segments> {
        let (a, b) = self.left_centres(r);
        let p = ccc_middle(ccc_cosine(a * a + b * b, r), long)?;
        Some(self.lrl_from(p, crate::frames::atan2(a, b)))
    }

    /// LRL from its middle angle p and the left-centre direction θ.
    #[inline(always)]
    fn lrl_from(&self, p: f64, theta: f64) -> Segments {
        let t = wrap_once(0.5 * p - theta);
        Segments {
            t,
            p,
            q: wrap_twice(p - t - self.heading_change),
        }
    }

    /// RLR (eq. 96, errata E8–E10).
    #[inline]
    fn rlr(&self, r: f64, long: bool) -> Option<Segments> {
        let (a, b) = self.right_centres(r);
        let p = ccc_middle(ccc_cosine(a * a + b * b, r), long)?;
        Some(self.rlr_from(p, crate::frames::atan2(a, b)))
    }

    /// RLR from its middle angle p and the right-centre direction θ.
    #[inline(always)]
    fn rlr_from(&self, p: f64, theta: f64) -> Segments {
        let t = wrap_once(0.5 * p + theta);
        Segments {
            t,
            p,
            q: wrap_twice(self.heading_change - t + p),
        }
    }

    /// The other CCC branch, with the middle circle on the other side of the line of centres and
    /// a middle turn p = acos c < π (the branch the paper printed, erratum E8). It lands on the
    /// goal but is never the shortest path; it is the continuation of RSL/LSR past tangency as
    /// the radius grows, which the modified-Dubins search uses. `None` for CSC words and where the
    /// word does not exist.
    #[inline]
    pub fn segments_short_middle(&self, word: Word, r: f64) -> Option<Segments> {
        match word {
            Word::Rlr => self.rlr(r, false),
            Word::Lrl => self.lrl(r, false),
            _ => None,
        }
    }

    /// The word on radius `r` with its τ, or `None` when it does not exist.
    #[inline]
    pub fn word_path(
        &self,
        word: Word,
        r: f64,
        turn_slope: f64,
        glide_slope: f64,
    ) -> Option<WordPath> {
        self.segments(word, r).map(|segments| WordPath {
            word,
            start: self.start,
            segments,
            radius: r,
            turn_slope,
            glide_slope,
            tau: segments.tau(word, r, turn_slope, glide_slope),
        })
    }

    /// All six words on radius `r` in the compact form (the fast core): 4 `atan2`, at most 2
    /// `acos` (only for CCC words that exist) and 4 square roots on top of the set-up.
    #[inline(always)]
    pub fn word_set(&self, r: f64, turn_slope: f64, glide_slope: f64) -> WordSet {
        let c = self.centres(r);
        let mut out = WordSet {
            start: self.start,
            radius: r,
            turn_slope,
            glide_slope,
            segments: [Segments::default(); 6],
            tau: [f64::INFINITY; 6],
            exists: [true, true, false, false, false, false],
        };
        // Every transcendental call first, back to back, and the arithmetic that uses them
        // after: the calls are independent, and the CPU overlaps them only while nothing waits
        // on a result in between (measured: 361 → ns).
        // RSR and RLR share the right-centre direction, LSL and LRL the left one.
        let (thr, thl) = (
            crate::frames::atan2(c.ar, c.br),
            crate::frames::atan2(c.al, c.bl),
        );
        let th_rl = c.p_rl.map(|p| (rsl_heading(c.a_rl, c.b_rl, p, r), p));
        let th_lr = c.p_lr.map(|p| (lsr_heading(c.a_lr, c.b_lr, p, r), p));
        let acos_r = ccc_acos(ccc_cosine(c.d2r, r));
        let acos_l = ccc_acos(ccc_cosine(c.d2l, r));
        let (p_rr, p_ll) = (libm::sqrt(c.d2r), libm::sqrt(c.d2l));
        let mut put = |word: Word, s: Segments| {
            let i = word.index();
            out.segments[i] = s;
            out.tau[i] = s.tau(word, r, turn_slope, glide_slope);
            out.exists[i] = true;
        };
        put(Word::Rsr, self.rsr_from(p_rr, thr, r));
        put(Word::Lsl, self.lsl_from(p_ll, thl, r));
        if let Some((theta, p)) = th_rl {
            put(Word::Rsl, self.rsl_with(theta, p));
        }
        if let Some((theta, p)) = th_lr {
            put(Word::Lsr, self.lsr_with(theta, p));
        }
        if let Some(alpha) = acos_r {
            put(Word::Rlr, self.rlr_from(ccc_middle_from(alpha, true), thr));
        }
        if let Some(alpha) = acos_l {
            put(Word::Lrl, self.lrl_from(ccc_middle_from(alpha, true), thl));
        }
        out
    }

    /// All six words on radius `r`, indexed by [`Word::index`] (built from [`Setup::word_set`]).
    #[inline]
    pub fn all_words(&self, r: f64, turn_slope: f64, glide_slope: f64) -> [Option<WordPath>; 6] {
        self.word_set(r, turn_slope, glide_slope).paths()
    }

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

/// Turn-centre geometry of a set-up on one radius (see [`Setup::centres`]).
#[derive(Debug, Clone, Copy)]
struct Centres {
    ar: f64,
    br: f64,
    d2r: f64,
    al: f64,
    bl: f64,
    d2l: f64,
    a_rl: f64,
    b_rl: f64,
    /// RSL straight length, `None` when RSL does not exist.
    p_rl: Option<f64>,
    a_lr: f64,
    b_lr: f64,
    /// LSR straight length, `None` when LSR does not exist.
    p_lr: Option<f64>,
}

/// RSL's straight heading θ = atan2(a, b) + atan2(2r, p) (eq. 86), as one `atan2` of the
/// product (b + ia)(p + i2r); |(b, a)| ≥ 2r > 0 where RSL exists, so it never vanishes.
#[inline(always)]
fn rsl_heading(a: f64, b: f64, p: f64, r: f64) -> f64 {
    crate::frames::atan2(a * p + 2.0 * r * b, b * p - 2.0 * r * a)
}

/// LSR's straight heading θ = atan2(a, b) − atan2(2r, p) = arg((b + ia)(p − i2r)) (eq. 88).
#[inline(always)]
fn lsr_heading(a: f64, b: f64, p: f64, r: f64) -> f64 {
    crate::frames::atan2(a * p - 2.0 * r * b, b * p + 2.0 * r * a)
}

/// Straight length of a mixed word from the vector (b, a) between its centres, or `None` when
/// the centres are closer than 2r (beyond the tangency tolerance).
#[inline(always)]
fn mixed_straight(a: f64, b: f64, r: f64) -> Option<f64> {
    let p2 = a * a + b * b - 4.0 * r * r;
    if p2 < -TANGENT_TOLERANCE * r * r {
        None
    } else {
        Some(tangent_length(p2, r))
    }
}

/// c = 1 − D²/(8r²), the bracket of eqs. 94/96 (D: distance between the outer centres).
#[inline(always)]
fn ccc_cosine(d2: f64, r: f64) -> f64 {
    1.0 - d2 / (8.0 * r * r)
}

/// Middle angle of a CCC word from its cosine c: p = 2π − acos c (erratum E8), or, for the
/// printed short-middle branch, p = acos c; `None` when the word does not exist.
#[inline(always)]
fn ccc_middle(c: f64, long: bool) -> Option<f64> {
    ccc_acos(c).map(|alpha| ccc_middle_from(alpha, long))
}

/// acos c of a CCC word's cosine (clamped within [`CCC_CLAMP_TOLERANCE`]), `None` when the word
/// does not exist.
#[inline(always)]
fn ccc_acos(c: f64) -> Option<f64> {
    if c < -1.0 - CCC_CLAMP_TOLERANCE {
        return None;
    }
    Some(libm::acos(c.max(-1.0)))
}

/// The middle angle of [`ccc_middle`] from α = acos c.
#[inline(always)]
fn ccc_middle_from(alpha: f64, long: bool) -> f64 {
    wrap_once(if long { TWO_PI - alpha } else { alpha })
}

/// All six words of one start/goal pair on one radius in a compact form (segments and τ per
/// word, indexed by [`Word::index`]); [`WordSet::path`] and [`WordSet::paths`] expand it into
/// [`WordPath`]s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WordSet {
    /// Start configuration.
    pub start: Config,
    /// Turn radius r, m.
    pub radius: f64,
    /// k_T: altitude lost per metre in the turns.
    pub turn_slope: f64,
    /// k_G: altitude lost per metre on the straight.
    pub glide_slope: f64,
    /// Segment parameters per word (zero where the word does not exist).
    pub segments: [Segments; 6],
    /// τ per word, m (+∞ where the word does not exist).
    pub tau: [f64; 6],
    /// Whether each word exists (RSR and LSL always do).
    pub exists: [bool; 6],
}

impl WordSet {
    /// τ of `word`, or `None` when it does not exist.
    #[inline]
    pub fn tau_of(&self, word: Word) -> Option<f64> {
        let i = word.index();
        self.exists[i].then_some(self.tau[i])
    }

    /// The path of `word`, or `None` when it does not exist.
    #[inline]
    pub fn path(&self, word: Word) -> Option<WordPath> {
        let i = word.index();
        self.exists[i].then(|| self.path_at(i))
    }

    /// The six paths, indexed by [`Word::index`] (`None` where a word does not exist).
    #[inline]
    pub fn paths(&self) -> [Option<WordPath>; 6] {
        Word::ALL.map(|w| self.path(w))
    }

    /// The word of least τ (ties go to the earlier word of [`Word::ALL`]; as [`least_tau`]).
    #[inline]
    pub fn least_tau(&self) -> WordPath {
        let mut best = 0; // RSR always exists.
        for i in 1..6 {
            if self.exists[i] && self.tau[i] < self.tau[best] {
                best = i;
            }
        }
        self.path_at(best)
    }

    /// The path of the word at index `i`, whether or not it exists.
    #[inline]
    fn path_at(&self, i: usize) -> WordPath {
        WordPath {
            word: Word::ALL[i],
            start: self.start,
            segments: self.segments[i],
            radius: self.radius,
            turn_slope: self.turn_slope,
            glide_slope: self.glide_slope,
            tau: self.tau[i],
        }
    }
}

/// Straight length of a mixed CSC word from p² = D² − 4r² (D: distance between the two turn
/// centres). p is ill-conditioned near tangency (rounding of order ε r² in p² becomes √ε r in p),
/// but the landing error of p = 0 there is only |D − 2r| ≈ p²/4r, so p² below 10⁻¹² r² is snapped
/// to 0 and p² ≥ −[`TANGENT_TOLERANCE`]·r² is accepted as tangent (notes).
#[inline(always)]
fn tangent_length(p2: f64, r: f64) -> f64 {
    if p2 < 1e-12 * r * r {
        0.0
    } else {
        libm::sqrt(p2)
    }
}

/// RSR/LSL whose turn centres (nearly) coincide: the goal lies on the start circle. The general
/// formula is exact there but, with θ the direction of a vanishing vector, may wrap t + q past
/// 2π (a spurious full loop); then, and only for p < [`ON_CIRCLE_TOLERANCE`]·r, the single arc
/// (`arc`, 0, 0) replaces it (it misses the goal by at most p).
#[inline(always)]
fn on_circle(general: Segments, arc: impl Fn() -> f64, r: f64) -> Segments {
    if general.p < ON_CIRCLE_TOLERANCE * r {
        let arc = arc();
        if general.t + general.q > arc + core::f64::consts::PI {
            return Segments {
                t: arc,
                p: 0.0,
                q: 0.0,
            };
        }
    }
    general
}

/// One Dubins word joining a start to a goal, with its radius and slopes: everything needed to
/// replay and sample it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WordPath {
    /// The word.
    pub word: Word,
    /// Start configuration.
    pub start: Config,
    /// Segment parameters.
    pub segments: Segments,
    /// Turn radius r, m.
    pub radius: f64,
    /// k_T: altitude lost per metre in the turns.
    pub turn_slope: f64,
    /// k_G: altitude lost per metre on the straight.
    pub glide_slope: f64,
    /// τ: altitude lost along the whole word, m.
    pub tau: f64,
}

/// One sample of a reference path.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading ψ, rad (continuous along the path: start heading plus the turns flown, not
    /// wrapped).
    pub psi: f64,
    /// Signed horizontal curvature, 1/m: + right, − left, 0 straight.
    pub curvature: f64,
    /// τ: altitude lost since the start, m.
    pub tau: f64,
    /// Horizontal distance flown since the start, m.
    pub s: f64,
}

impl WordPath {
    /// Horizontal length, m.
    #[inline]
    pub fn length(&self) -> f64 {
        self.segments.length(self.word, self.radius)
    }

    /// Horizontal length of each segment, m.
    #[inline]
    pub fn segment_lengths(&self) -> [f64; 3] {
        let r = self.radius;
        let s = self.segments;
        let middle = if self.word.is_ccc() { r * s.p } else { s.p };
        [r * s.t, middle, r * s.q]
    }

    /// Altitude lost on each segment, m (sums to [`WordPath::tau`]).
    #[inline]
    pub fn segment_taus(&self) -> [f64; 3] {
        let kinds = self.word.kinds();
        let lengths = self.segment_lengths();
        let mut taus = [0.0; 3];
        for i in 0..3 {
            taus[i] = lengths[i] * self.slope_of(kinds[i]);
        }
        taus
    }

    #[inline]
    fn slope_of(&self, kind: SegmentKind) -> f64 {
        match kind {
            SegmentKind::Straight => self.glide_slope,
            _ => self.turn_slope,
        }
    }

    /// Replays the word through the operators (82)–(84) and returns the end configuration.
    pub fn end(&self) -> Config {
        let kinds = self.word.kinds();
        let amounts = self.segments.amounts();
        let mut c = self.start;
        for i in 0..3 {
            c = apply_segment(c, kinds[i], amounts[i], self.radius);
        }
        c
    }

    /// The configuration at the start of each segment and at the end: [start, joint 1, joint 2,
    /// end].
    pub fn joints(&self) -> [Config; 4] {
        let kinds = self.word.kinds();
        let amounts = self.segments.amounts();
        let mut out = [self.start; 4];
        for i in 0..3 {
            out[i + 1] = apply_segment(out[i], kinds[i], amounts[i], self.radius);
        }
        out
    }

    /// The point reached after losing altitude `tau` (clamped to [0, τ]). Allocation-free.
    pub fn point_at(&self, tau: f64) -> Sample {
        self.point_with(&self.joints(), Along::Tau(tau))
    }

    /// The point after flying horizontal distance `s` (clamped to [0, length]). Allocation-free.
    pub fn point_at_length(&self, s: f64) -> Sample {
        self.point_with(&self.joints(), Along::Length(s))
    }

    fn point_with(&self, joints: &[Config; 4], along: Along) -> Sample {
        let kinds = self.word.kinds();
        let lengths = self.segment_lengths();
        let mut tau0 = 0.0;
        let mut s0 = 0.0;
        for i in 0..3 {
            let slope = self.slope_of(kinds[i]);
            let seg_tau = lengths[i] * slope;
            // Distance into this segment, or None if the point lies beyond it.
            let into = match along {
                Along::Tau(tau) => {
                    let rest = tau - tau0;
                    if rest <= seg_tau || i == 2 {
                        Some(if slope > 0.0 { rest / slope } else { 0.0 })
                    } else {
                        None
                    }
                }
                Along::Length(s) => {
                    let rest = s - s0;
                    if rest <= lengths[i] || i == 2 {
                        Some(rest)
                    } else {
                        None
                    }
                }
            };
            if let Some(into) = into {
                let into = into.clamp(0.0, lengths[i]);
                return self.sample_in_segment(joints[i], kinds[i], into, tau0, s0, slope);
            }
            tau0 += seg_tau;
            s0 += lengths[i];
        }
        // Unreachable in practice (i == 2 always returns); keep a defined value.
        self.sample_in_segment(joints[3], kinds[2], 0.0, self.tau, self.length(), 0.0)
    }

    #[inline]
    fn sample_in_segment(
        &self,
        from: Config,
        kind: SegmentKind,
        distance: f64,
        tau0: f64,
        s0: f64,
        slope: f64,
    ) -> Sample {
        let r = self.radius;
        let amount = match kind {
            SegmentKind::Straight => distance,
            _ => distance / r,
        };
        let c = apply_segment(from, kind, amount, r);
        Sample {
            x: c.x,
            y: c.y,
            psi: c.psi,
            curvature: kind.curvature_sign() / r,
            tau: tau0 + distance * slope,
            s: s0 + distance,
        }
    }

    /// Samples the path at each τ in `taus` (clamped to [0, τ]) into `out`, which is cleared
    /// first and reused (no allocation once its capacity suffices).
    pub fn sample_into(&self, taus: &[f64], out: &mut Vec<Sample>) {
        out.clear();
        let joints = self.joints();
        for &tau in taus {
            out.push(self.point_with(&joints, Along::Tau(tau)));
        }
    }

    /// Samples `n` points evenly spaced in τ from 0 to τ (both ends included when n ≥ 2) into
    /// `out` (cleared first, reused).
    pub fn sample_even_into(&self, n: usize, out: &mut Vec<Sample>) {
        out.clear();
        let joints = self.joints();
        for k in 0..n {
            let tau = if n > 1 {
                self.tau * (k as f64) / ((n - 1) as f64)
            } else {
                0.0
            };
            out.push(self.point_with(&joints, Along::Tau(tau)));
        }
    }

    /// `n` points evenly spaced in τ, in a new vector.
    pub fn sample(&self, n: usize) -> Vec<Sample> {
        let mut out = Vec::with_capacity(n);
        self.sample_even_into(n, &mut out);
        out
    }
}

#[derive(Debug, Clone, Copy)]
enum Along {
    Tau(f64),
    Length(f64),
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

/// The word of least τ among those that exist (τ_min, eq. 63). RSR always exists, so there is
/// always one. Ties go to the earlier word of [`Word::ALL`]. Bit for bit the result of
/// [`least_tau`] over [`all_words`], faster ([`Setup::least_tau_path`] skips words that cannot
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
        if best.map_or(true, |b| w.tau < b.tau) {
            best = Some(*w);
        }
    }
    best
}

/// The word of least horizontal length in `words` (the classical Dubins shortest path).
pub fn least_length(words: &[Option<WordPath>]) -> Option<WordPath> {
    let mut best: Option<WordPath> = None;
    for w in words.iter().flatten() {
        if best.map_or(true, |b| w.length() < b.length()) {
            best = Some(*w);
        }
    }
    best
}

/// Checks a bank angle σ for planning: finite, in (0, 89°].
fn check_bank(bank: f64) -> Result<()> {
    let limit = crate::frames::deg_to_rad(89.0);
    if !(bank.is_finite() && bank > 0.0 && bank <= limit) {
        return Err(invalid(
            "dubins.bank",
            format!("must be a finite angle in (0, 89°] (radians), got {bank}"),
        ));
    }
    Ok(())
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

/// The least-τ word at bank σ for a canopy (see [`all_words_for`]).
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
        if best.map_or(true, |(t, _)| tau < t) {
            best = Some((tau, heading));
        }
    }
    best.map(|(_, heading)| heading)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::deg_to_rad;
    use crate::model::canopy::Preset;

    const K_T: f64 = 0.55;
    const K_G: f64 = 0.47;

    #[test]
    fn wrap_snaps_just_below_two_pi() {
        assert_eq!(wrap_angle(TWO_PI - 1e-7), 0.0);
        assert_eq!(wrap_angle(-1e-18), 0.0);
        assert!((wrap_angle(TWO_PI - 1e-5) - (TWO_PI - 1e-5)).abs() < 1e-12);
        assert!((wrap_angle(-0.5) - (TWO_PI - 0.5)).abs() < 1e-15);
        assert!((wrap_angle(3.0 * TWO_PI + 1.0) - 1.0).abs() < 1e-12);
        assert!(wrap_angle(f64::NAN).is_nan());
    }

    /// The floor-free fast path of `wrap_angle` and the branch-free `wrap_once` give the bits of
    /// the reference a − 2π·floor(a/2π) with its snap, including at the edges of each interval.
    #[test]
    fn wraps_match_the_floor_formula_bit_for_bit() {
        let reference = |a: f64| {
            let w = a - TWO_PI * libm::floor(a / TWO_PI);
            if w.is_nan() || (0.0..=TWO_PI - WRAP_SNAP).contains(&w) {
                w
            } else {
                0.0
            }
        };
        let mut values = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
        ];
        for k in -3..=5 {
            let m = k as f64 * TWO_PI;
            let mut up = m;
            let mut down = m;
            for _ in 0..64 {
                values.extend([up, down, m + WRAP_SNAP, m - WRAP_SNAP, m - 2e-7]);
                up = f64::from_bits(up.to_bits() + 1);
                down = if down == 0.0 {
                    -5e-324
                } else if down > 0.0 {
                    f64::from_bits(down.to_bits() - 1)
                } else {
                    f64::from_bits(down.to_bits() + 1)
                };
            }
        }
        for i in 0..200_000 {
            values.push(-19.0 + 38.0 * (i as f64 * 0.618_033_988_749_894_9).fract());
        }
        for a in values {
            let r = reference(a);
            assert_eq!(wrap_angle(a).to_bits(), r.to_bits(), "wrap_angle({a:e})");
            // wrap_once steps once by 2π in [−2π, 4π) and falls back to wrap_angle outside:
            // the same bits, except that it keeps the sign of −0.
            if a != 0.0 {
                assert_eq!(wrap_once(a).to_bits(), r.to_bits(), "wrap_once({a:e})");
                // Two steps: the same bits in [−2π, 4π), equal up to rounding below −2π.
                let two = wrap_twice(a);
                if (-TWO_PI..2.0 * TWO_PI).contains(&a) {
                    assert_eq!(two.to_bits(), r.to_bits(), "wrap_twice({a:e})");
                } else {
                    assert!(
                        (two - r).abs() < 1e-12 || (two - r).abs() > TWO_PI - 1e-6,
                        "{a:e}"
                    );
                }
            }
        }
        assert!(wrap_angle(f64::NAN).is_nan() && wrap_once(f64::NAN).is_nan());
        assert_eq!(wrap_once(-0.0).to_bits(), (-0.0f64).to_bits());
    }

    /// The least-τ word of the set-up is the least-τ of the six expanded paths (same word on
    /// ties), on random, coincident, on-circle and tangent configurations and with turns much
    /// steeper than the glide.
    #[test]
    fn least_tau_path_is_the_least_of_all_words() {
        let mut checked = 0;
        for i in 0..20_000 {
            let a = i as f64 * 0.754_877_666_2;
            let r = 5.0 + 40.0 * (0.5 + 0.5 * libm::sin(0.37 * a));
            let spread = [0.5, 2.0, 4.0, 30.0][i % 4] * r;
            let start = Config::new(
                spread * libm::sin(3.1 * a),
                spread * libm::cos(1.7 * a),
                7.0 * a,
            );
            let goal = match i % 5 {
                0 => Config::new(start.x, start.y, start.psi + TWO_PI), // coincident
                1 => {
                    // On the start's right circle.
                    let c = turn_right(start, 0.3 * a % TWO_PI, r);
                    Config::new(c.x, c.y, c.psi)
                }
                2 => {
                    // RSL tangent: straight of length 0 between the two arcs.
                    let c = turn_left(turn_right(start, 1.3, r), 0.7, r);
                    Config::new(c.x, c.y, c.psi)
                }
                _ => Config::new(5.0 * libm::cos(a), -4.0 * libm::sin(2.3 * a), -3.0 * a),
            };
            let (k_t, k_g) = [(K_T, K_G), (3.0 * K_G, K_G), (0.3, 0.33)][i % 3];
            let setup = Setup::new(start, goal).unwrap();
            let full = setup.word_set(r, k_t, k_g);
            let least = setup.least_tau_path(r, k_t, k_g);
            assert_eq!(least, full.least_tau(), "case {i}");
            assert_eq!(Some(least), least_tau(&full.paths()), "case {i}");
            checked += 1;
        }
        assert_eq!(checked, 20_000);
    }

    /// The heading-free approach is the least-τ word's straight when the goal heading is set to
    /// it: the word's last arc vanishes, and no other final heading needs less altitude.
    #[test]
    fn free_heading_approach_is_the_best_final_heading() {
        for i in 0..500 {
            let a = i as f64 * 0.618_033_988_749_894_9;
            let r = 20.0 + 30.0 * (a % 1.0);
            let start = Config::new(
                400.0 * libm::sin(2.1 * a),
                400.0 * libm::cos(1.3 * a),
                7.0 * a,
            );
            let Some(heading) = free_heading_approach(start, r, K_T, K_G) else {
                continue;
            };
            let tau_at = |psi: f64| {
                min_altitude_path(start, Config::new(0.0, 0.0, psi), r, K_T, K_G)
                    .unwrap()
                    .tau
            };
            let best = tau_at(heading);
            for k in 0..72 {
                let other = tau_at(k as f64 * TWO_PI / 72.0);
                assert!(
                    best <= other + 1e-6 * r,
                    "case {i}: {best} > {other} at {k}"
                );
            }
            let path =
                min_altitude_path(start, Config::new(0.0, 0.0, heading), r, K_T, K_G).unwrap();
            assert!(
                path.segments.q < 1e-6 || path.segments.q > TWO_PI - 1e-6,
                "case {i}"
            );
        }
        // The origin inside the left turn circle.
        assert_eq!(
            free_heading_approach(Config::new(0.0, 5.0, 0.0), 10.0, K_T, K_G),
            None
        );
    }

    /// The compact word set expands into the same paths as the single-word entry points.
    #[test]
    fn word_set_expands_into_all_words() {
        let start = Config::new(-30.0, 12.0, 2.0);
        let set = word_set(start, Config::ORIGIN, 10.0, K_T, K_G).unwrap();
        let all = all_words(start, Config::ORIGIN, 10.0, K_T, K_G).unwrap();
        for w in Word::ALL {
            assert_eq!(set.path(w), all[w.index()]);
            assert_eq!(set.tau_of(w), all[w.index()].map(|p| p.tau));
            assert_eq!(set.exists[w.index()], all[w.index()].is_some());
        }
        assert!(set.exists[..2].iter().all(|&e| e));
        assert!(word_set(start, Config::ORIGIN, 0.0, K_T, K_G).is_err());
    }

    /// The shared-pieces `all_words` and the one-word path agree exactly.
    #[test]
    fn all_words_matches_single_words() {
        for i in 0..3000 {
            let a = i as f64 * 0.754_877_666_2;
            let start = Config::new(
                90.0 * libm::sin(3.1 * a),
                70.0 * libm::cos(1.7 * a),
                7.0 * a,
            );
            let goal = Config::new(5.0 * libm::cos(a), -4.0 * libm::sin(2.3 * a), -3.0 * a);
            let r = 5.0 + 40.0 * (0.5 + 0.5 * libm::sin(0.37 * a));
            let setup = Setup::new(start, goal).unwrap();
            let all = setup.all_words(r, K_T, K_G);
            for w in Word::ALL {
                assert_eq!(all[w.index()], setup.word_path(w, r, K_T, K_G), "{w}");
            }
        }
    }

    #[test]
    fn labels_round_trip_and_mirror() {
        for w in Word::ALL {
            assert_eq!(Word::from_label(w.label()).unwrap(), w);
            assert_eq!(Word::ALL[w.index()], w);
            assert_eq!(w.mirrored().mirrored(), w);
            let k = w.kinds();
            let m = w.mirrored().kinds();
            for i in 0..3 {
                assert_eq!(k[i].curvature_sign(), -m[i].curvature_sign());
            }
            assert_eq!(w.is_ccc(), k[1] != SegmentKind::Straight);
        }
        assert!(Word::from_label("SSS").is_err());
    }

    /// A hand-checked case: start 100 m behind the target heading north-east, goal (0, 0, 0).
    #[test]
    fn hand_case_lands_and_costs_sum_segments() {
        let start = Config::new(-300.0, -120.0, deg_to_rad(60.0));
        let r = 20.0;
        let words = all_words(start, Config::ORIGIN, r, K_T, K_G).unwrap();
        for p in words.iter().flatten() {
            let end = p.end();
            assert!(end.distance(&Config::ORIGIN) < 1e-9 * r, "{}", p.word);
            assert!(wrap_angle(end.psi + 1e-12) < 1e-9);
            let taus = p.segment_taus();
            assert!((taus.iter().sum::<f64>() - p.tau).abs() < 1e-9);
        }
        // All four CSC words exist this far away; the CCC words cannot (d > 4r).
        assert!(words[..4].iter().all(Option::is_some));
        assert!(words[4].is_none() && words[5].is_none());
        let best = min_altitude_path(start, Config::ORIGIN, r, K_T, K_G).unwrap();
        assert!(words.iter().flatten().all(|w| w.tau >= best.tau));
    }

    #[test]
    fn sampling_follows_the_path() {
        let start = Config::new(-60.0, 40.0, deg_to_rad(200.0));
        let r = 25.0;
        let mut buf = Vec::new();
        for p in all_words(start, Config::ORIGIN, r, K_T, K_G)
            .unwrap()
            .iter()
            .flatten()
        {
            let a = p.point_at(0.0);
            assert!((a.x - start.x).abs() < 1e-12 && (a.y - start.y).abs() < 1e-12);
            let b = p.point_at(p.tau);
            assert!(libm::hypot(b.x, b.y) < 1e-9 * r);
            assert!((b.s - p.length()).abs() < 1e-9);
            // Clamped outside [0, τ].
            assert_eq!(p.point_at(-5.0).tau, 0.0);
            assert!((p.point_at(p.tau + 50.0).tau - p.tau).abs() < 1e-9);
            p.sample_even_into(101, &mut buf);
            assert_eq!(buf.len(), 101);
            let cap = buf.capacity();
            let kinds = p.word.kinds();
            let lengths = p.segment_lengths();
            for pair in buf.windows(2) {
                assert!(pair[1].tau >= pair[0].tau && pair[1].s >= pair[0].s);
                // Chord no longer than the arc between samples.
                let chord = libm::hypot(pair[1].x - pair[0].x, pair[1].y - pair[0].y);
                assert!(chord <= pair[1].s - pair[0].s + 1e-9);
            }
            for smp in &buf {
                // Curvature is ±1/r in the turns, 0 on the straight; ψ advances with it.
                let seg = if smp.s <= lengths[0] {
                    0
                } else if smp.s <= lengths[0] + lengths[1] {
                    1
                } else {
                    2
                };
                let expected = kinds[seg].curvature_sign() / r;
                let on_boundary = [lengths[0], lengths[0] + lengths[1]]
                    .iter()
                    .any(|b| (smp.s - b).abs() < 1e-9);
                assert!(on_boundary || (smp.curvature - expected).abs() < 1e-15);
            }
            // The same samples through a τ list, with the buffer reused.
            let taus: Vec<f64> = buf.iter().map(|s| s.tau).collect();
            let copy = buf.clone();
            p.sample_into(&taus, &mut buf);
            assert_eq!(buf.capacity(), cap);
            for (x, y) in copy.iter().zip(&buf) {
                assert!((x.x - y.x).abs() < 1e-9 && (x.psi - y.psi).abs() < 1e-12);
            }
            let mid = p.point_at_length(0.5 * p.length());
            assert!((mid.s - 0.5 * p.length()).abs() < 1e-9);
        }
    }

    #[test]
    fn invalid_input_names_the_field() {
        let bad = Config::new(f64::NAN, 0.0, 0.0);
        let e = all_words(bad, Config::ORIGIN, 10.0, K_T, K_G).unwrap_err();
        assert!(e.to_string().contains("start.x"), "{e}");
        let e = all_words(
            Config::ORIGIN,
            Config::new(0.0, 1.0, f64::INFINITY),
            10.0,
            K_T,
            K_G,
        )
        .unwrap_err();
        assert!(e.to_string().contains("goal.psi"), "{e}");
        let e = all_words(Config::ORIGIN, Config::ORIGIN, -1.0, K_T, K_G).unwrap_err();
        assert!(e.to_string().contains("dubins.radius"), "{e}");
        let e = min_altitude_path(Config::ORIGIN, Config::ORIGIN, 1.0, 0.0, K_G).unwrap_err();
        assert!(e.to_string().contains("dubins.turn_slope"), "{e}");
        let c = Preset::Parafoil1.canopy();
        let perf = c.performance(c.reference_density);
        let e = all_words_for(&perf, 0.0, Config::ORIGIN, Config::ORIGIN).unwrap_err();
        assert!(e.to_string().contains("dubins.bank"), "{e}");
        let e = altitude_margin_for(&perf, Config::ORIGIN, f64::NAN).unwrap_err();
        assert!(e.to_string().contains("dubins.tau_f"), "{e}");
    }

    #[test]
    fn margin_at_the_planning_limit() {
        let c = Preset::Parafoil1.canopy();
        let perf = c.performance(c.reference_density);
        let start = Config::new(-400.0, 150.0, deg_to_rad(135.0));
        let tau_min = min_altitude_path_for(&perf, perf.max_bank, start, Config::ORIGIN)
            .unwrap()
            .tau;
        let m = altitude_margin_for(&perf, start, tau_min + 0.5 * perf.tau_360()).unwrap();
        assert!((m.tau_min - tau_min).abs() < 1e-9);
        assert!((m.tau_360 - perf.tau_360()).abs() < 1e-9);
        assert!((m.eta - 0.5).abs() < 1e-12);
        assert_eq!(m.word, m.path.word);
        let low = altitude_margin_for(&perf, start, tau_min - 1.0).unwrap();
        assert!(low.eta < 0.0);
        // Straight in from behind: τ_min = k_G d exactly, η = 0 at that altitude.
        let behind = Config::new(-500.0, 0.0, 0.0);
        let m = altitude_margin_for(&perf, behind, 500.0 * perf.glide_slope).unwrap();
        assert!(m.eta.abs() < 1e-12, "{m:?}");
    }

    /// With k_T > k_G a longer word can lose less altitude, so words are ranked by τ.
    #[test]
    fn least_tau_is_not_always_least_length() {
        let r = 10.0;
        let steep = 3.0 * K_G; // σ ≈ 70°
        let mut differs = 0;
        for i in 0..2000 {
            let a = i as f64 * 0.618_033_988_7 * TWO_PI;
            let start = Config::new(-40.0 * libm::cos(a * 0.37), 25.0 * libm::sin(a), a);
            let words = all_words(start, Config::ORIGIN, r, steep, K_G).unwrap();
            let t = least_tau(&words).unwrap();
            let l = least_length(&words).unwrap();
            assert!(t.tau <= l.tau && t.length() >= l.length());
            if t.tau < l.tau - 1e-9 {
                differs += 1;
            }
        }
        assert!(differs > 0);
    }
}
