//! The τ costs of all six words on one radius at once ([`WordSet`], [`Setup::word_set`]): the
//! fast core every planner calls.

use super::setup::{ccc_acos, ccc_cosine, ccc_middle_from, lsr_heading, rsl_heading, Setup};
use super::words::{Config, Segments, Word, WordPath};

impl Setup {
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

    /// The word of least τ (ties go to the earlier word of [`Word::ALL`]; as [`least_tau`](super::least_tau)).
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
    pub(super) fn path_at(&self, i: usize) -> WordPath {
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
