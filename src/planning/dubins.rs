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
//! The cost is set by libm (all transcendental math goes through it, for determinism); the
//! code around it computes each shared quantity once and keeps the hot path free of validation,
//! allocation and data-dependent branches on angles:
//! - [`Setup`] (once per start/goal pair): 1 `atan2` (Γ), 2 `sincos` (λ, μ), 1 `sqrt`; λ and μ
//!   are wrapped without `floor` ([`wrap_angle`]'s fast path, same bits).
//! - [`Setup::word_set`] (all six words, compact [`WordSet`]): 4 `atan2` (RSR/RLR and LSL/LRL
//!   share the direction between their outer centres; each mixed word's two inverse tangents
//!   are one `atan2` of a product), 4 `sqrt`, and 1 `acos` per CCC word that exists (none when
//!   the outer centres are more than 4r apart). Wraps are branch-free ±2π steps.
//! - [`Setup::least_tau_path`] (the least-τ word, what [`min_altitude_path`] and
//!   [`altitude_margin_for`] ask): the same words, evaluated in order of a libm-free lower bound
//!   of their τ and skipped once the bound exceeds the best τ found (about 1.1 words evaluated
//!   per query far from the goal, 2.7 within a few radii). Its result is bit for bit the full
//!   scan's.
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

/// W(a) for the bounded differences of angles inside the synthesis (|a| < 6π): the same value as
/// [`wrap_angle`] up to rounding (two ±2π steps instead of a − 2π·floor(a/2π)), branch-free.
#[inline(always)]
fn wrap_near(a: f64) -> f64 {
    let w = shift_once(shift_once(a));
    if !(0.0..TWO_PI).contains(&w) {
        return wrap_far(a); // out of the bounded range, or NaN (rare)
    }
    snap_below_two_pi(w)
}

/// [`wrap_angle`] out of line, for the rare fallback of [`wrap_near`] (keeps the inlined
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

/// The radius-independent set-up of a start/goal pair (corrected eqs. 78–81, errata E1–E2):
/// Γ, λ = W(ψ0 − Γ), μ = W(ψf − Γ), d and their sines and cosines. Build it once and evaluate any
/// word at any radius with [`Setup::segments`] (the modified-Dubins iteration does exactly that).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setup {
    /// Start configuration.
    pub start: Config,
    /// Goal configuration.
    pub goal: Config,
    /// Line-of-sight angle Γ (eq. 78), rad; 0 when d = 0.
    pub gamma: f64,
    /// λ = W(ψ0 − Γ) (eq. 79 corrected).
    pub lambda: f64,
    /// μ = W(ψf − Γ) (eq. 80 corrected).
    pub mu: f64,
    /// Distance d (eq. 81), m.
    pub d: f64,
    sin_l: f64,
    cos_l: f64,
    sin_m: f64,
    cos_m: f64,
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
        let d = libm::sqrt(dx * dx + dy * dy);
        let gamma = if d > 0.0 { libm::atan2(dy, dx) } else { 0.0 };
        let lambda = wrap_angle(start.psi - gamma);
        let mu = wrap_angle(goal.psi - gamma);
        let (sin_l, cos_l) = libm::sincos(lambda);
        let (sin_m, cos_m) = libm::sincos(mu);
        Setup {
            start,
            goal,
            gamma,
            lambda,
            mu,
            d,
            sin_l,
            cos_l,
            sin_m,
            cos_m,
        }
    }

    /// The vector (b, a) between the two right-turn centres in the line-of-sight frame (RSR,
    /// RLR): its direction is the straight's heading θ of RSR.
    #[inline(always)]
    fn right_centres(&self, r: f64) -> (f64, f64) {
        (
            r * (self.cos_m - self.cos_l),
            self.d + r * (self.sin_l - self.sin_m),
        )
    }

    /// As [`Setup::right_centres`] for the two left-turn centres (LSL, LRL).
    #[inline(always)]
    fn left_centres(&self, r: f64) -> (f64, f64) {
        (
            r * (self.cos_l - self.cos_m),
            self.d - r * self.sin_l + r * self.sin_m,
        )
    }

    /// Right start centre to left goal centre (RSL).
    #[inline(always)]
    fn right_left_centres(&self, r: f64) -> (f64, f64) {
        (
            -r * (self.cos_l + self.cos_m),
            self.d + r * (self.sin_l + self.sin_m),
        )
    }

    /// Left start centre to right goal centre (LSR).
    #[inline(always)]
    fn left_right_centres(&self, r: f64) -> (f64, f64) {
        (
            r * (self.cos_l + self.cos_m),
            self.d - r * (self.sin_l + self.sin_m),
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
            r,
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
                Some(self.rsr_from(libm::sqrt(a * a + b * b), libm::atan2(a, b), r))
            }
            Word::Lsl => {
                let (a, b) = self.left_centres(r);
                Some(self.lsl_from(libm::sqrt(a * a + b * b), libm::atan2(a, b), r))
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
            t: wrap_near(theta - self.lambda),
            p,
            q: wrap_near(self.mu - theta),
        };
        on_circle(general, || wrap_near(self.mu - self.lambda), r)
    }

    /// LSL (eq. 92) from the left-centre distance p and direction θ: always exists.
    #[inline(always)]
    fn lsl_from(&self, p: f64, theta: f64, r: f64) -> Segments {
        let general = Segments {
            t: wrap_near(self.lambda - theta),
            p,
            q: wrap_near(theta - self.mu),
        };
        on_circle(general, || wrap_near(self.lambda - self.mu), r)
    }

    /// RSL (eq. 86, erratum E3) from the vector (b, a) between its centres and its straight
    /// length p (it exists while the centres are at least 2r apart).
    #[inline(always)]
    fn rsl_from(&self, a: f64, b: f64, p: f64, r: f64) -> Segments {
        // θ = atan2(a, b) + atan2(2r, p), as one atan2 of the product (b + ia)(p + i2r);
        // |(b, a)| ≥ 2r > 0 here, so the product never vanishes.
        let theta = libm::atan2(a * p + 2.0 * r * b, b * p - 2.0 * r * a);
        Segments {
            t: wrap_near(theta - self.lambda),
            p,
            q: wrap_near(theta - self.mu),
        }
    }

    /// LSR (eq. 88, erratum E4), as [`Setup::rsl_from`].
    #[inline(always)]
    fn lsr_from(&self, a: f64, b: f64, p: f64, r: f64) -> Segments {
        // θ = atan2(a, b) − atan2(2r, p) = arg((b + ia)(p − i2r)).
        let theta = libm::atan2(a * p - 2.0 * r * b, b * p + 2.0 * r * a);
        Segments {
            t: wrap_near(self.lambda - theta),
            p,
            q: wrap_near(self.mu - theta),
        }
    }

    /// RSL from the shared centres, `None` when it does not exist.
    #[inline(always)]
    fn rsl(&self, c: &Centres) -> Option<Segments> {
        Some(self.rsl_from(c.a_rl, c.b_rl, c.p_rl?, c.r))
    }

    /// LSR from the shared centres, `None` when it does not exist.
    #[inline(always)]
    fn lsr(&self, c: &Centres) -> Option<Segments> {
        Some(self.lsr_from(c.a_lr, c.b_lr, c.p_lr?, c.r))
    }

    /// LRL (eq. 94, erratum E8): exists while the left centres are at most 4r apart.
    #[inline]
    fn lrl(&self, r: f64, long: bool) -> Option<Segments> {
        let (a, b) = self.left_centres(r);
        let p = ccc_middle(ccc_cosine(a * a + b * b, r), long)?;
        Some(self.lrl_from(p, libm::atan2(a, b)))
    }

    /// LRL from its middle angle p and the left-centre direction θ.
    #[inline(always)]
    fn lrl_from(&self, p: f64, theta: f64) -> Segments {
        let t = wrap_near(self.lambda + 0.5 * p - theta);
        Segments {
            t,
            p,
            q: wrap_near(self.lambda - t + p - self.mu),
        }
    }

    /// RLR (eq. 96, errata E8–E10).
    #[inline]
    fn rlr(&self, r: f64, long: bool) -> Option<Segments> {
        let (a, b) = self.right_centres(r);
        let p = ccc_middle(ccc_cosine(a * a + b * b, r), long)?;
        Some(self.rlr_from(p, libm::atan2(a, b)))
    }

    /// RLR from its middle angle p and the right-centre direction θ.
    #[inline(always)]
    fn rlr_from(&self, p: f64, theta: f64) -> Segments {
        let t = wrap_near(-self.lambda + 0.5 * p + theta);
        Segments {
            t,
            p,
            q: wrap_near(self.mu - self.lambda - t + p),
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
        let mut put = |word: Word, s: Segments| {
            let i = word.index();
            out.segments[i] = s;
            out.tau[i] = s.tau(word, r, turn_slope, glide_slope);
            out.exists[i] = true;
        };
        // RSR and RLR share the right-centre direction, LSL and LRL the left one.
        let (thr, thl) = (libm::atan2(c.ar, c.br), libm::atan2(c.al, c.bl));
        put(Word::Rsr, self.rsr_from(libm::sqrt(c.d2r), thr, r));
        put(Word::Lsl, self.lsl_from(libm::sqrt(c.d2l), thl, r));
        if let Some(s) = self.rsl(&c) {
            put(Word::Rsl, s);
        }
        if let Some(s) = self.lsr(&c) {
            put(Word::Lsr, s);
        }
        if let Some(p) = ccc_middle(ccc_cosine(c.d2r, r), true) {
            put(Word::Rlr, self.rlr_from(p, thr));
        }
        if let Some(p) = ccc_middle(ccc_cosine(c.d2l, r), true) {
            put(Word::Lrl, self.lrl_from(p, thl));
        }
        out
    }

    /// All six words on radius `r`, indexed by [`Word::index`] (built from [`Setup::word_set`]).
    #[inline]
    pub fn all_words(&self, r: f64, turn_slope: f64, glide_slope: f64) -> [Option<WordPath>; 6] {
        self.word_set(r, turn_slope, glide_slope).paths()
    }

    /// The word of least τ on radius `r`: the same path, bit for bit, as
    /// `least_tau(&self.all_words(..))`, but words are evaluated in order of a cheap lower
    /// bound of their τ and skipped once that bound exceeds the best τ found, which saves most
    /// `atan2`/`acos` calls.
    ///
    /// The bounds use no transcendental call: the straight length p is exact, and the turns
    /// are bounded through their sum modulo 2π (RSR: t + q ≡ μ − λ, LSL: t + q ≡ λ − μ,
    /// RSL/LSR: t − q ≡ ±(μ − λ), so t + q ≥ the distance of μ − λ to 0 mod 2π; CCC: a bound
    /// of the middle turn p ≥ π from the centre distance)
    /// and, for CSC words, through each turn with the straight's heading θ = atan2(a, b)
    /// confined to |θ| ≤ |a|/b; a slack of [`BOUND_SLACK`] rad covers the wrap snaps and
    /// rounding. Rounding is monotone, so a bound below a word's exact turn total stays below
    /// its computed τ.
    #[inline]
    pub fn least_tau_path(&self, r: f64, turn_slope: f64, glide_slope: f64) -> WordPath {
        let c = self.centres(r);
        let (p_rr, p_ll) = (libm::sqrt(c.d2r), libm::sqrt(c.d2l));
        let (c_rlr, c_lrl) = (ccc_cosine(c.d2r, r), ccc_cosine(c.d2l, r));
        let turn = r * turn_slope;
        let (lambda, mu) = (self.lambda, self.mu);
        let w_ml = wrap_near(mu - lambda);
        let w_lm = wrap_near(lambda - mu);
        // Turn totals from the sums modulo 2π (valid for every word, and for the single arc
        // RSR/LSL take on the start circle) ...
        let mixed_turns = (w_ml.min(TWO_PI - w_ml) - BOUND_SLACK).max(0.0);
        let (rsr_sum, lsl_sum) = (same_side_turns(w_ml), same_side_turns(w_lm));
        // ... and from each turn separately, with the straight's heading θ within ±ε of the
        // line of sight (tight far from the goal, where the sums bound only half the words).
        let e = heading_spread(c.ar, c.br);
        let rsr_turns = if p_rr < ON_CIRCLE_TOLERANCE * r {
            rsr_sum
        } else {
            rsr_sum.max(arc_bound(-lambda, e) + arc_bound(mu, e))
        };
        let e = heading_spread(c.al, c.bl);
        let lsl_turns = if p_ll < ON_CIRCLE_TOLERANCE * r {
            lsl_sum
        } else {
            lsl_sum.max(arc_bound(lambda, e) + arc_bound(-mu, e))
        };
        let rsl = c.p_rl.map_or(f64::INFINITY, |p| {
            let (a, b) = (c.a_rl, c.b_rl);
            let e = heading_spread(a * p + 2.0 * r * b, b * p - 2.0 * r * a);
            let turns = mixed_turns.max(arc_bound(-lambda, e) + arc_bound(-mu, e));
            turn * turns + glide_slope * p
        });
        let lsr = c.p_lr.map_or(f64::INFINITY, |p| {
            let (a, b) = (c.a_lr, c.b_lr);
            let e = heading_spread(a * p - 2.0 * r * b, b * p + 2.0 * r * a);
            let turns = mixed_turns.max(arc_bound(lambda, e) + arc_bound(mu, e));
            turn * turns + glide_slope * p
        });
        let straight = |p: f64| if p < ON_CIRCLE_TOLERANCE * r { 0.0 } else { p };
        let mut bound = [
            turn * rsr_turns + glide_slope * straight(p_rr),
            turn * lsl_turns + glide_slope * straight(p_ll),
            rsl,
            lsr,
            turn * ccc_turns(c_rlr, p_rr, r),
            turn * ccc_turns(c_lrl, p_ll, r),
        ];
        if bound.iter().any(|b| b.is_nan()) {
            return self.least_tau_full_scan(r, turn_slope, glide_slope);
        }
        let mut best = 6;
        let mut best_tau = f64::INFINITY;
        let mut best_segments = Segments::default();
        let (mut thr, mut thl) = (None, None);
        let direction =
            |slot: &mut Option<f64>, a: f64, b: f64| *slot.get_or_insert_with(|| libm::atan2(a, b));
        loop {
            // The unevaluated word of least bound (the earliest on ties).
            let mut k = 6;
            let mut least = f64::INFINITY;
            for (i, &b) in bound.iter().enumerate() {
                if b < least {
                    least = b;
                    k = i;
                }
            }
            if k == 6 || least > best_tau {
                break;
            }
            bound[k] = f64::INFINITY;
            // RSR and RLR share the right-centre direction, LSL and LRL the left one.
            let segments = match k {
                0 => Some(self.rsr_from(p_rr, direction(&mut thr, c.ar, c.br), r)),
                4 => ccc_middle(c_rlr, true)
                    .map(|p| self.rlr_from(p, direction(&mut thr, c.ar, c.br))),
                1 => Some(self.lsl_from(p_ll, direction(&mut thl, c.al, c.bl), r)),
                5 => ccc_middle(c_lrl, true)
                    .map(|p| self.lrl_from(p, direction(&mut thl, c.al, c.bl))),
                2 => self.rsl(&c),
                _ => self.lsr(&c),
            };
            let Some(segments) = segments else { continue };
            let tau = segments.tau(Word::ALL[k], r, turn_slope, glide_slope);
            if tau < best_tau || (tau == best_tau && k < best) {
                best = k;
                best_tau = tau;
                best_segments = segments;
            }
        }
        if best == 6 || !best_tau.is_finite() {
            // Overflowing input: keep the exact semantics of the full scan.
            return self.least_tau_full_scan(r, turn_slope, glide_slope);
        }
        WordPath {
            word: Word::ALL[best],
            start: self.start,
            segments: best_segments,
            radius: r,
            turn_slope,
            glide_slope,
            tau: best_tau,
        }
    }
}

impl Setup {
    /// The fallback of [`Setup::least_tau_path`] (non-finite intermediate values).
    #[cold]
    #[inline(never)]
    fn least_tau_full_scan(&self, r: f64, turn_slope: f64, glide_slope: f64) -> WordPath {
        self.word_set(r, turn_slope, glide_slope).least_tau()
    }
}

/// Angle slack of the τ lower bounds of [`Setup::least_tau_path`], rad: covers the two
/// [`WRAP_SNAP`]s of t and q and rounding, with a wide margin.
pub const BOUND_SLACK: f64 = 1e-5;

/// Lower bound of t + q for RSR/LSL given w = W(±(μ − λ)): t + q ≡ w (mod 2π) and t + q ≥ 0,
/// so t + q ≥ w unless w is within the slack of 2π (then t + q may be ≈ 0).
#[inline(always)]
fn same_side_turns(w: f64) -> f64 {
    if w > TWO_PI - 2.0 * BOUND_SLACK {
        0.0
    } else {
        (w - BOUND_SLACK).max(0.0)
    }
}

/// ε ≥ |θ| for θ = atan2(a, b) (|atan x| ≤ |x|), or π when b ≤ 0 (no information).
#[inline(always)]
fn heading_spread(a: f64, b: f64) -> f64 {
    if b > 0.0 {
        (a.abs() / b).min(core::f64::consts::PI)
    } else {
        core::f64::consts::PI
    }
}

/// Lower bound of W(x) over x ∈ [x0 − ε, x0 + ε] (ε ≤ π): W(x0 − ε) unless the interval reaches
/// a multiple of 2π (or the snap below it), then 0; less [`BOUND_SLACK`] for rounding.
#[inline(always)]
fn arc_bound(x0: f64, e: f64) -> f64 {
    let low = wrap_near(x0 - e);
    if low + 2.0 * e < TWO_PI - BOUND_SLACK {
        (low - BOUND_SLACK).max(0.0)
    } else {
        0.0
    }
}

/// Lower bound of t + p + q for a CCC word (long middle, erratum E8) from its cosine c and the
/// distance D between its outer centres: acos c = 2 asin(D/4r) ≤ πD/4r (asin x ≤ πx/2 on
/// [0, 1]), so p = 2π − acos c ≥ π(2 − D/4r) ≥ π, unless c ≈ 1 (then p wraps to ≈ 0); +∞ when
/// the word does not exist.
#[inline(always)]
fn ccc_turns(c: f64, centre_distance: f64, r: f64) -> f64 {
    if c < -1.0 - CCC_CLAMP_TOLERANCE {
        f64::INFINITY
    } else if c < 1.0 - 1e-9 {
        core::f64::consts::PI * (2.0 - centre_distance / (4.0 * r)) - BOUND_SLACK
    } else {
        0.0
    }
}

/// Turn-centre geometry of a set-up on one radius (see [`Setup::centres`]).
#[derive(Debug, Clone, Copy)]
struct Centres {
    r: f64,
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
    if c < -1.0 - CCC_CLAMP_TOLERANCE {
        return None;
    }
    let alpha = libm::acos(c.max(-1.0));
    Some(wrap_near(if long { TWO_PI - alpha } else { alpha }))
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

    /// The floor-free fast path of `wrap_angle` and the branch-free `wrap_near` give the bits of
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
            // wrap_near sums two steps of 2π below −2π: equal up to rounding there, bit for bit
            // in [−2π, 4π) except that it keeps the sign of −0.
            let n = wrap_near(a);
            if (-TWO_PI..2.0 * TWO_PI).contains(&a) && a != 0.0 {
                assert_eq!(n.to_bits(), r.to_bits(), "wrap_near({a:e})");
            } else {
                assert!(
                    (n - r).abs() < 1e-12 || (n - r).abs() > TWO_PI - 1e-6,
                    "{a:e}"
                );
            }
        }
        assert!(wrap_angle(f64::NAN).is_nan() && wrap_near(f64::NAN).is_nan());
        assert_eq!(wrap_near(-0.0).to_bits(), (-0.0f64).to_bits());
    }

    /// The pruned least-τ search returns exactly the full scan's path, on random, coincident,
    /// on-circle and tangent configurations and with turns much steeper than the glide.
    #[test]
    fn least_tau_path_is_the_full_scan() {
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
            let pruned = setup.least_tau_path(r, k_t, k_g);
            assert_eq!(pruned, full.least_tau(), "case {i}");
            assert_eq!(Some(pruned), least_tau(&full.paths()), "case {i}");
            checked += 1;
        }
        assert_eq!(checked, 20_000);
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
