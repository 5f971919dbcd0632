//! The reference trajectory a plan hands to the tracking controller (paper Sec. IV step 5:
//! x_d(τ), y_d(τ), ψ_d(τ)), sampled in τ in the wind-fixed planning frame, plus its picture in the
//! ground frame through the drift integral.

use glam::DVec2;

use crate::frames::{wrap_pi, PlanningFrame};
use crate::wind::drift::DriftTable;

/// One sample of a reference trajectory (wind-fixed planning frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReferencePoint {
    /// Altitude lost since the plan's start, m (the paper's τ).
    pub tau: f64,
    /// Wind-fixed x (along the required final heading), m.
    pub x: f64,
    /// Wind-fixed y (90° clockwise of x), m.
    pub y: f64,
    /// Heading in the planning frame, radians (unwrapped: continuous along the path).
    pub psi: f64,
    /// Signed horizontal curvature, 1/m (positive = right turn).
    pub curvature: f64,
    /// Bank σ that gives `curvature` in the planning model, radians.
    pub bank: f64,
}

/// A reference trajectory: samples ascending in τ, starting at τ = 0 at `start_height`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Reference {
    /// Height AGL where τ = 0, m.
    pub start_height: f64,
    /// The samples, τ ascending.
    pub points: Vec<ReferencePoint>,
}

impl Reference {
    /// Empty reference with room for `capacity` samples.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            start_height: 0.0,
            points: Vec::with_capacity(capacity),
        }
    }

    /// τ at the last sample (0 for an empty reference).
    pub fn tau_end(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.tau)
    }

    /// Where altitude lost `tau` falls among the samples: `(i, t)`, the value there being
    /// v[i] + (v[i + 1] − v[i]) t, or `(i, None)` where it is held at the sample `i` (an end).
    /// `None` for an empty reference. Also indexes per-sample values kept beside the reference
    /// (the guidance's turn drift). Allocation-free; O(log n).
    pub(crate) fn locate(&self, tau: f64) -> Option<(usize, Option<f64>)> {
        let pts = &self.points;
        let (first, last) = (pts.first()?, pts.last()?);
        if tau <= first.tau || pts.len() == 1 {
            return Some((0, None));
        }
        if tau >= last.tau {
            return Some((pts.len() - 1, None));
        }
        let i = pts
            .partition_point(|p| p.tau <= tau)
            .saturating_sub(1)
            .min(pts.len() - 2);
        let span = pts[i + 1].tau - pts[i].tau;
        Some((
            i,
            Some(if span > 0.0 {
                (tau - pts[i].tau) / span
            } else {
                0.0
            }),
        ))
    }

    /// The reference at altitude lost `tau`, linearly interpolated; held at the ends.
    /// Allocation-free; O(log n).
    pub(crate) fn at_tau(&self, tau: f64) -> Option<ReferencePoint> {
        let pts = &self.points;
        let (i, t) = self.locate(tau)?;
        let Some(t) = t else {
            return Some(pts[i]);
        };
        let (a, b) = (pts[i], pts[i + 1]);
        let lerp = |u: f64, v: f64| u + (v - u) * t;
        Some(ReferencePoint {
            tau,
            x: lerp(a.x, b.x),
            y: lerp(a.y, b.y),
            psi: lerp(a.psi, b.psi),
            curvature: lerp(a.curvature, b.curvature),
            bank: lerp(a.bank, b.bank),
        })
    }

    /// Final position error (m) and heading error (rad, wrapped) against the target (0, 0, 0).
    pub fn terminal_error(&self) -> (f64, f64) {
        self.points
            .last()
            .map_or((f64::INFINITY, f64::INFINITY), |p| {
                (libm::hypot(p.x, p.y), libm::fabs(wrap_pi(p.psi)))
            })
    }

    /// The reference in the ground frame: (north, east, height AGL) per sample (eqs. 30–31 inverted:
    /// ground = wind-fixed − D(h)).
    pub(crate) fn ground_track(
        &self,
        frame: &PlanningFrame,
        drift: &DriftTable,
    ) -> Vec<(DVec2, f64)> {
        self.points
            .iter()
            .map(|p| {
                let h = (self.start_height - p.tau).max(0.0);
                (drift.to_ground(frame.to_ground(DVec2::new(p.x, p.y)), h), h)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_in_tau_and_holds_ends() {
        let mut r = Reference::with_capacity(2);
        r.start_height = 100.0;
        r.points.push(ReferencePoint {
            tau: 0.0,
            x: -10.0,
            ..Default::default()
        });
        r.points.push(ReferencePoint {
            tau: 10.0,
            x: 0.0,
            psi: 1.0,
            ..Default::default()
        });
        let m = r.at_tau(2.5).unwrap();
        assert!((m.x + 7.5).abs() < 1e-12 && (m.psi - 0.25).abs() < 1e-12);
        assert_eq!(r.at_tau(-1.0).unwrap().x, -10.0);
        assert_eq!(r.at_tau(99.0).unwrap().x, 0.0);
        assert!(Reference::default().at_tau(0.0).is_none());
    }
}
