//! Cold starts and the choice among windings (Sec. III.E's root-finding needs initial
//! guesses): the initial paths (a Bézier and the CSC references costing τ_f) ranked by
//! [`Preference`], the screened multi-start over fitted CSC references and a grid of constants,
//! and the offset continuation.

use super::linalg::{norm3, solve3};
use super::polish::Attempt;
use super::problem::{MinEnergyProblem, Setup};
use super::settings::{
    Preference, DIRECT_MAX_SEGMENTS, DIRECT_MIN_SEGMENTS, DIRECT_SEGMENT_TURN, MIN_STEPS,
    PRUNE_FACTOR, SHOOTING_INTERVALS_MAX, SHOOTING_INTERVAL_RADII,
};
use super::MinEnergySolver;
use crate::frames::TWO_PI;

/// Keeps in `slot` whichever failed attempt (with its winding) ends nearest the target.
pub(super) fn keep_least_residual(slot: &mut Option<(Attempt, i32)>, att: Attempt, m: i32) {
    if slot.as_ref().is_none_or(|(w, _)| att.residual < w.residual) {
        *slot = Some((att, m));
    }
}

impl MinEnergySolver {
    /// Screened multi-start from the fixed candidate set; returns the converged attempt (if
    /// any), the iterations spent and the best failed attempt.
    #[allow(clippy::type_complexity)]
    pub(super) fn multistart(
        &self,
        setup: &Setup,
    ) -> (Option<(Attempt, i32)>, usize, Option<(Attempt, i32)>) {
        let setup = *setup;
        let mut iterations = 0;
        let mut worst: Option<(Attempt, i32)> = None;
        let mut best: Option<(Attempt, i32)> = None;
        // Candidates: the law fitted to each CSC reference path that uses exactly τ_f (winding from
        // the reference), and a fixed grid of scaled constants (winding: nearest multiple of 2π to
        // the candidate's free end-point heading). Each is screened with one coarse integration
        // and Levenberg–Marquardt runs from the [`SCREENED_STARTS`] smallest screened residuals,
        // in that order, until one converges.
        let mut candidates = [([0.0; 3], 0i32, f64::INFINITY); CANDIDATES];
        let mut count = 0;
        let coarse = Setup {
            steps: (setup.steps / 4).max(MIN_STEPS / 2),
            ..setup
        };
        let mut push = |a: [f64; 3], m: Option<i32>, count: &mut usize| {
            let e = self.integrate(&coarse, &coarse.coefficients(&a), coarse.steps);
            let m = m.unwrap_or_else(|| libm::round(e.state[2] / TWO_PI) as i32);
            let r = norm3(&Self::residual(&coarse, &e, m));
            candidates[*count] = (a, m, if r.is_finite() { r } else { f64::INFINITY });
            *count += 1;
        };
        for word in CSC_WORDS {
            if let Some((a0, m)) = self.reference_guess(&setup, word) {
                push(a0, Some(m), &mut count);
            }
        }
        for a0 in grid_guesses() {
            push(a0, None, &mut count);
        }
        let list = &mut candidates[..count];
        list.sort_by(|p, q| p.2.total_cmp(&q.2));
        let mut found = 0;
        for &(a0, m, _) in list.iter().take(self.screened_starts) {
            let att = self.levenberg_marquardt(&setup, a0, m);
            iterations += att.iterations;
            if att.converged {
                if best
                    .as_ref()
                    .is_none_or(|(b, _): &(Attempt, i32)| att.energy < b.energy)
                {
                    best = Some((att, m));
                }
                found += 1;
                if found >= self.solutions_compared {
                    break;
                }
                continue;
            }
            keep_least_residual(&mut worst, att, m);
        }
        (best, iterations, worst)
    }

    /// Starts from the direct transcription (see [`Transcription`]) initialised on each CSC
    /// reference path that costs exactly τ_f: the law fitted to each transcribed optimum is
    /// polished by Levenberg–Marquardt, cheapest transcribed cost first.
    #[allow(clippy::type_complexity)]
    pub(super) fn direct_starts(
        &mut self,
        setup: &Setup,
    ) -> (Option<(Attempt, i32)>, usize, Option<(Attempt, i32)>) {
        let r_min = setup.length;
        let length_estimate = setup.tau_f / self.perf.glide_slope;
        let nseg = libm::ceil(length_estimate / (DIRECT_SEGMENT_TURN * r_min));
        let nseg = if nseg.is_finite() {
            (nseg as usize).clamp(DIRECT_MIN_SEGMENTS, DIRECT_MAX_SEGMENTS)
        } else {
            DIRECT_MAX_SEGMENTS
        };
        if self.direct.segments != nseg {
            self.direct.resize(nseg);
        }
        const MOST: usize = 9;
        let intervals = libm::ceil(length_estimate / (SHOOTING_INTERVAL_RADII * r_min));
        let intervals = if intervals.is_finite() {
            (intervals as usize)
                .clamp(2, SHOOTING_INTERVALS_MAX)
                .min(setup.steps)
        } else {
            SHOOTING_INTERVALS_MAX
        };
        // References: the CSC words that can cost exactly τ_f, with their windings.
        let mut references = [((0.0, 0.0), 0.0, 0.0, 0.0, 0.0, 0i32); 4];
        let mut reference_count = 0;
        for word in CSC_WORDS {
            if let Some((r, t, p, q)) = self.reference_radius(setup, word) {
                let end = setup.start[2] + word.0 * t + word.1 * q;
                let m = libm::round(end / TWO_PI) as i32;
                references[reference_count] = (word, r, t, p, q, m);
                reference_count += 1;
            }
        }
        if reference_count == 0 {
            return (None, 0, None);
        }
        // Windings tried: the least-turning one (nearest multiple of 2π to the start heading)
        // and its neighbours, and each reference's own.
        let nearest = libm::round(setup.start[2] / TWO_PI) as i32;
        let mut windings = [0i32; MOST];
        let mut winding_count = 0;
        for m in [nearest, nearest - 1, nearest + 1]
            .into_iter()
            .chain(references[..reference_count].iter().map(|r| r.5))
        {
            if !windings[..winding_count].contains(&m) {
                windings[winding_count] = m;
                winding_count += 1;
            }
        }
        if self.preference == Preference::StayNearTarget {
            return self.direct_starts_near(
                setup,
                &references[..reference_count],
                &windings[..winding_count],
                length_estimate,
                intervals,
            );
        }
        let mut candidates = [(f64::INFINITY, 0i32, [0.0; 3]); MOST];
        let mut nodes = [[[0.0; 3]; SHOOTING_INTERVALS_MAX]; MOST];
        let mut count = 0;
        for pass in 0..winding_count + 1 {
            let Some((length, m)) = self.initialise_pass(
                setup,
                &references[..reference_count],
                &windings[..winding_count],
                pass,
                length_estimate,
            ) else {
                continue;
            };
            let Some((cost, fitted)) =
                self.transcribe(setup, length, &mut nodes[count][..intervals])
            else {
                continue;
            };
            candidates[count] = (cost, m, fitted);
            count += 1;
        }
        let mut order = [0usize; MOST];
        for (i, o) in order.iter_mut().enumerate() {
            *o = i;
        }
        order[..count].sort_by(|&p, &q| candidates[p].0.total_cmp(&candidates[q].0));
        let mut iterations = 0;
        let mut best: Option<(Attempt, i32)> = None;
        let mut worst: Option<(Attempt, i32)> = None;
        let mut found = 0;
        for &index in order[..count].iter() {
            let (cost, m, fitted) = candidates[index];
            // The transcribed cost Σ κ² h approximates 2 × the law's ½∫κ² ds closely (a few
            // per cent), and candidates come cheapest first: once one has converged, a
            // candidate whose transcription costs clearly more cannot win.
            if let Some((b, _)) = &best {
                if cost > PRUNE_FACTOR * 2.0 * b.energy {
                    break;
                }
            }
            let (att, its) = self.polish(setup, fitted, m, &mut nodes[index][..intervals]);
            iterations += its;
            if att.converged {
                if best.as_ref().is_none_or(|(b, _)| att.energy < b.energy) {
                    best = Some((att, m));
                }
                found += 1;
                if found >= self.solutions_compared {
                    break;
                }
            } else {
                keep_least_residual(&mut worst, att, m);
            }
        }
        (best, iterations, worst)
    }

    /// Sets the transcription's initial path for `pass` (0: the smooth Bézier start; k > 0:
    /// winding `windings[k − 1]` from the CSC reference whose winding is nearest, then the
    /// widest, the difference spread as a uniform extra turn rate). Returns (length, winding).
    pub(super) fn initialise_pass(
        &mut self,
        setup: &Setup,
        references: &[CscReference],
        windings: &[i32],
        pass: usize,
        length_estimate: f64,
    ) -> Option<(f64, i32)> {
        let smooth = pass == 0;
        let m = if smooth { 0 } else { windings[pass - 1] };
        let &(word, r, t, p, q, own) = references.iter().min_by(|a, b| {
            (a.5 - m)
                .abs()
                .cmp(&(b.5 - m).abs())
                .then(b.1.total_cmp(&a.1))
        })?;
        Some(if smooth {
            self.direct
                .initialise_smooth(setup.start, length_estimate, 0)
        } else {
            self.direct
                .initialise(setup.start, word, r, t, p, q, m - own)
        })
    }

    /// [`Preference::StayNearTarget`]: the initial paths are ranked by their farthest point from
    /// the target (whole r_min), and each is transcribed and polished only when its turn comes,
    /// the first that converges winning (a transcription is a full SQP solve: ranking by the
    /// initial paths saves all but one or two of them).
    #[allow(clippy::type_complexity)]
    pub(super) fn direct_starts_near(
        &mut self,
        setup: &Setup,
        references: &[CscReference],
        windings: &[i32],
        length_estimate: f64,
        intervals: usize,
    ) -> (Option<(Attempt, i32)>, usize, Option<(Attempt, i32)>) {
        const MOST: usize = 9;
        let mut ranked = [(i64::MAX, 0usize); MOST];
        let mut count = 0;
        for pass in 0..(windings.len() + 1).min(MOST) {
            if let Some((length, _)) =
                self.initialise_pass(setup, references, windings, pass, length_estimate)
            {
                let farthest = self.direct.farthest(setup.start, length);
                ranked[count] = (libm::floor(farthest / setup.length) as i64, pass);
                count += 1;
            }
        }
        ranked[..count].sort_unstable();
        let mut iterations = 0;
        let mut worst: Option<(Attempt, i32)> = None;
        let mut nodes = [[0.0; 3]; SHOOTING_INTERVALS_MAX];
        for &(_, pass) in &ranked[..count] {
            let Some((length, m)) =
                self.initialise_pass(setup, references, windings, pass, length_estimate)
            else {
                continue;
            };
            let Some((_, fitted)) = self.transcribe(setup, length, &mut nodes[..intervals]) else {
                continue;
            };
            let (att, its) = self.polish(setup, fitted, m, &mut nodes[..intervals]);
            iterations += its;
            if att.converged {
                return (Some((att, m)), iterations, worst);
            }
            keep_least_residual(&mut worst, att, m);
        }
        (None, iterations, worst)
    }

    /// Continuation in the offset: the start position is scaled by λ (heading and altitude
    /// margin η kept) from a short problem that the multi-start solves up to the real one, each
    /// stage warm-started from the previous (the family deforms continuously as the offset
    /// grows, while the screened guesses lose their basin at large offsets).
    pub(super) fn distance_continuation(
        &mut self,
        problem: &MinEnergyProblem,
    ) -> Option<(Attempt, i32, Setup, usize)> {
        let tau_360 = problem.perf.tau_360();
        let full = self.prepare(problem).ok()?;
        let margin = (problem.tau_f - self.tau_min_csc(&full)?) / tau_360;
        if !(margin > 0.0) {
            return None;
        }
        let at = |solver: &mut MinEnergySolver, lambda: f64| -> Option<Setup> {
            let mut p = *problem;
            p.start.0 *= lambda;
            p.start.1 *= lambda;
            let mut s = solver.prepare(&p).ok()?;
            s.tau_f = solver.tau_min_csc(&s)? + margin * tau_360;
            if lambda >= 1.0 {
                s.tau_f = problem.tau_f;
            }
            Some(s)
        };
        let mut iterations = 0;
        let mut lambda = 0.0;
        let mut current: Option<(Attempt, i32, Setup)> = None;
        for first in [0.4, 0.25, 0.12] {
            let s = at(self, first)?;
            let (found, it, _) = self.multistart(&s);
            iterations += it;
            if let Some((att, m)) = found {
                current = Some((att, m, s));
                lambda = first;
                break;
            }
        }
        let (mut att, m, mut s) = current?;
        let mut step = 0.15;
        while lambda < 1.0 {
            let next = (lambda + step).min(1.0);
            let ns = at(self, next)?;
            let c = s.coefficients(&att.scaled);
            let trial = self.levenberg_marquardt(&ns, ns.scaled(&c), m);
            iterations += trial.iterations;
            if trial.converged {
                att = trial;
                s = ns;
                lambda = next;
                step = (step * 1.5).min(0.5);
            } else {
                step *= 0.5;
                if step < 0.01 {
                    return None;
                }
            }
        }
        Some((att, m, s, iterations))
    }
}

/// The four CSC words as (first turn, second turn) directions, +1 = right (ψ increasing).
pub(super) const CSC_WORDS: [(f64, f64); 4] = [(1.0, 1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0)];

/// Points along a reference path used to fit the guidance law.
pub(super) const REFERENCE_POINTS: usize = 48;

/// Segment lengths (t, p, q) of the CSC word `word` (turn signs: +1 right, −1 left) from `start`
/// to (0, 0, 0) at radius `r`, from the Dubins synthesis (corrected eqs. 85–90).
pub(super) fn csc_segments(start: [f64; 3], r: f64, word: (f64, f64)) -> Option<(f64, f64, f64)> {
    use crate::planning::dubins::{Config, Setup, Word};
    let w = match word {
        (a, b) if a > 0.0 && b > 0.0 => Word::Rsr,
        (a, b) if a < 0.0 && b < 0.0 => Word::Lsl,
        (a, _) if a > 0.0 => Word::Rsl,
        _ => Word::Lsr,
    };
    let from = Config {
        x: start[0],
        y: start[1],
        psi: start[2],
    };
    Setup::new_unchecked(from, Config::ORIGIN)
        .segments(w, r)
        .map(|s| (s.t, s.p, s.q))
}

impl MinEnergySolver {
    /// Altitude cost of a CSC word at radius `r`: turns at k(1/r), the straight at k_G.
    pub(super) fn csc_cost(
        &self,
        setup: &Setup,
        r: f64,
        word: (f64, f64),
    ) -> Option<(f64, f64, f64, f64)> {
        let (t, p, q) = csc_segments(setup.start, r, word)?;
        let (k_turn, _) = self.table.eval(1.0 / r);
        Some((r * k_turn * (t + q) + self.perf.glide_slope * p, t, p, q))
    }

    /// Least CSC cost at r_min (an upper bound of the Dubins τ_min; enough to hold the altitude
    /// margin fixed during continuation).
    pub(super) fn tau_min_csc(&self, setup: &Setup) -> Option<f64> {
        CSC_WORDS
            .iter()
            .filter_map(|w| self.csc_cost(setup, setup.length, *w).map(|c| c.0))
            .reduce(f64::min)
    }

    /// Initial guess from the CSC word `word` whose radius (≥ r_min) makes it cost exactly τ_f:
    /// the law's constants are the least-squares fit of −(c1 x + c2 y + c3) to the reference
    /// path's curvature at [`REFERENCE_POINTS`] points evenly spaced along it. Returns the scaled
    /// unknowns and the reference's winding.
    pub(super) fn reference_guess(
        &self,
        setup: &Setup,
        word: (f64, f64),
    ) -> Option<([f64; 3], i32)> {
        let (r, t, p, q) = self.reference_radius(setup, word)?;
        self.fit_reference(setup, word, r, t, p, q)
    }

    /// The radius r ≥ r_min at which the CSC word `word` costs exactly τ_f, with its segment
    /// lengths (t, p, q) there.
    pub(super) fn reference_radius(
        &self,
        setup: &Setup,
        word: (f64, f64),
    ) -> Option<(f64, f64, f64, f64)> {
        let r_min = setup.length;
        let tau_f = setup.tau_f;
        let (cost0, ..) = self.csc_cost(setup, r_min, word)?;
        if !(cost0 <= tau_f) {
            return None;
        }
        // Bracket on a geometric grid, then bisect in log r.
        let (mut lo, mut hi) = (r_min, r_min);
        let mut bracketed = false;
        for _ in 0..60 {
            hi = lo * 1.5;
            match self.csc_cost(setup, hi, word) {
                Some((c, ..)) if c >= tau_f => {
                    bracketed = true;
                    break;
                }
                Some(_) => lo = hi,
                None => break,
            }
        }
        if !bracketed {
            return None;
        }
        for _ in 0..40 {
            let mid = libm::sqrt(lo * hi);
            match self.csc_cost(setup, mid, word) {
                Some((c, ..)) if c < tau_f => lo = mid,
                _ => hi = mid,
            }
        }
        let r = lo;
        let (_, t, p, q) = self.csc_cost(setup, r, word)?;
        Some((r, t, p, q))
    }

    /// The law least-squares-fitted to the CSC path (`word`, radius `r`, segments t, p, q).
    pub(super) fn fit_reference(
        &self,
        setup: &Setup,
        word: (f64, f64),
        r: f64,
        t: f64,
        p: f64,
        q: f64,
    ) -> Option<([f64; 3], i32)> {
        // Walk the reference and accumulate the normal equations of κ_i = −(c1 x + c2 y + c3).
        let total = r * (t + q) + p;
        if !(total > 0.0) {
            return None;
        }
        let [mut x, mut y, mut psi] = setup.start;
        let mut ata = [[0.0; 3]; 3];
        let mut atb = [0.0; 3];
        let ds = total / REFERENCE_POINTS as f64;
        // Segment boundaries in arc length.
        let (b1, b2) = (r * t, r * t + p);
        let mut s = 0.0;
        for _ in 0..REFERENCE_POINTS {
            // Advance by ds through the segments (exact arc and line geometry).
            let mut remaining = ds;
            while remaining > 0.0 {
                let (limit, kappa) = if s < b1 {
                    (b1, word.0 / r)
                } else if s < b2 {
                    (b2, 0.0)
                } else {
                    (total, word.1 / r)
                };
                let step = remaining.min(limit - s).max(0.0);
                let step = if step <= 0.0 { remaining } else { step };
                if kappa == 0.0 {
                    let (sn, cs) = libm::sincos(psi);
                    x += step * cs;
                    y += step * sn;
                } else {
                    let next = psi + kappa * step;
                    let (s0, c0) = libm::sincos(psi);
                    let (s1, c1) = libm::sincos(next);
                    x += (s1 - s0) / kappa;
                    y -= (c1 - c0) / kappa;
                    psi = next;
                }
                s += step;
                remaining -= step;
            }
            let kappa = if s - 0.5 * ds < b1 {
                word.0 / r
            } else if s - 0.5 * ds < b2 {
                0.0
            } else {
                word.1 / r
            };
            let row = [x, y, 1.0];
            for i in 0..3 {
                for j in 0..3 {
                    ata[i][j] += row[i] * row[j];
                }
                atb[i] -= row[i] * kappa;
            }
        }
        let c = solve3(&ata, &atb)?;
        let turned = setup.start[2] + word.0 * t + word.1 * q;
        let m = libm::round(turned / TWO_PI) as i32;
        Some((setup.scaled(&c), m))
    }
}

/// Number of screened candidates: 4 CSC fits and the grid.
pub(super) const CANDIDATES: usize = 4 + GRID_A12.len() * GRID_A12.len() * GRID_A3.len();

pub(super) const GRID_A12: [f64; 5] = [-0.6, -0.2, 0.0, 0.2, 0.6];
pub(super) const GRID_A3: [f64; 3] = [-0.3, 0.0, 0.3];

/// The fixed grid of scaled constants (each a curvature × r_min at the offset distance).
pub(super) fn grid_guesses() -> impl Iterator<Item = [f64; 3]> {
    GRID_A12.into_iter().flat_map(|a1| {
        GRID_A12
            .into_iter()
            .flat_map(move |a2| GRID_A3.into_iter().map(move |a3| [a1, a2, a3]))
    })
}

/// A CSC reference path costing exactly τ_f: (word's turn signs, radius, first turn, straight,
/// last turn, winding).
pub(super) type CscReference = ((f64, f64), f64, f64, f64, f64, i32);
