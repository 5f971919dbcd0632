//! In-flight estimate of the wind error W̃ (eq. 36) and of the canopy's airspeed factor from the
//! measured ground velocity: a Kalman filter (the `wind_error_kalman` addition) whose state also
//! carries the two angle errors of the navigation (Table 3), so that they are not read as wind.
//!
//! Measurement model, each guidance cycle: the GPS ground velocity v_m less the a priori wind
//! W_ap(h) and the horizontal air velocity `a` the guidance expects (the nominal canopy at its own
//! bank and brake commands, along the measured heading) is, to first order,
//!
//! z = W̃ + s·a − δψ·a⊥ + δχ·v_m⊥ + v,
//!
//! - W̃ = (W̃_n, W̃_e): the wind error, a random walk of diffusion `drift_psd` per axis;
//! - s: the airspeed factor − 1 (mass and lift dispersions make the canopy fly faster or slower
//!   than nominal; +10 % mass is +4.9 % airspeed, eq. 20), nearly constant;
//! - δψ: the heading error (the air velocity points δψ off the measured heading; a⊥ is `a` turned
//!   90° clockwise), and δχ: the error of the ground-track direction of the GPS velocity (v_m⊥
//!   likewise): Table 3's two angle channels, Gauss–Markov of 1σ `angle_sigma` and correlation
//!   time `angle_correlation_s`;
//! - v: white, density `noise_psd` per axis (the GPS speed noise and what the first-order model of
//!   the bank and brake lags leaves).
//!
//! A low-pass of z (the estimator before this one) books all of it as wind: the airspeed error as
//! an apparent wind along the heading, the angle errors as one across it (2° of a 9 m/s canopy is
//! 0.3 m/s, booked over a 100 s descent 30 m). Here the turns make s observable (a straight leg
//! sees W̃ + s·a along one direction only; a change of heading separates them), and the angle
//! errors are told from the wind by their time scale (seconds, against the wind error's minutes).
//! The prior covariance is the bound's, so the estimate is usable within seconds of release.
//!
//! A sixth state, the sink-rate factor q (the canopy sinks (1 + q) × the nominal rate at the
//! same bank and brake), is measured by the vertical channel ([`WindEstimator::update_sink`],
//! the `performance_estimate` addition): the descent rate the navigation's heights give less
//! the nominal model's, z_v = q·sink + v_v. Its prior couples it to s: a mass error moves the
//! airspeed and the sink rate alike (eq. 20, the glide unchanged), a lift or drag error the glide
//! (eq. 106), so q = s + g with g, the glide-slope factor, independent of s
//! (var q = σ_s² + σ_g², cov(s, q) = σ_s²). A measured q then also moves s in straight flight,
//! where the horizontal channel alone cannot tell s from the wind along the heading. The other
//! five states never read the sixth (H has no sixth column, so their gains and covariances are
//! those of the five-state filter): without vertical updates the sixth only follows s through
//! the prior's coupling, and with `performance_estimate` off the flights are the five-state
//! filter's bit for bit.
//!
//! Six states, 6×6 covariance in fixed arrays: nothing allocates per update.

use glam::DVec2;

/// Number of states: W̃_n, W̃_e, s, δψ, δχ, q.
const N: usize = 6;

/// Index of the sink-rate factor state q.
const SINK: usize = 5;

/// The estimator's tuning, in terms of the canopy (see the module docs for what each means).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindEstimateTuning {
    /// 1σ of the wind error per axis before the first measurement, m/s.
    pub prior_wind_sigma: f64,
    /// 1σ of the airspeed factor before the first measurement (dimensionless).
    pub prior_scale_sigma: f64,
    /// Random-walk diffusion of the wind error per axis, m²/s³.
    pub drift_psd: f64,
    /// Random-walk diffusion of the airspeed factor, 1/s.
    pub scale_drift_psd: f64,
    /// 1σ of each navigation angle error (heading, ground track), radians.
    pub angle_sigma: f64,
    /// Correlation time of the navigation angle errors, s.
    pub angle_correlation_s: f64,
    /// Measurement error density per axis (white-noise equivalent), m²/s.
    pub noise_psd: f64,
    /// 1σ of the glide-slope factor g = q − s before the first measurement (dimensionless).
    pub prior_glide_sigma: f64,
    /// Vertical measurement error density (white-noise equivalent), m²/s.
    pub sink_noise_psd: f64,
    /// Bound on |W̃|, m/s (the estimate is scaled back onto it).
    pub wind_bound: f64,
    /// Bound on |s|.
    pub scale_bound: f64,
}

/// Table 3's angle channels: 1σ 2°; their correlation time (ours, as the navigation model's:
/// `crate::sim::navigation`), s.
pub const ANGLE_SIGMA_DEG: f64 = 2.0;
/// See [`ANGLE_SIGMA_DEG`].
pub const ANGLE_CORRELATION_S: f64 = 10.0;

/// Correlation time of the measurement errors the angle states do not explain, s (the tracking
/// loop's heading and track errors wander over about this long).
pub const MEASUREMENT_CORRELATION_S: f64 = 10.0;

impl WindEstimateTuning {
    /// The tuning for a canopy of straight-glide airspeed `airspeed` (V0), stated in V0 so that it
    /// scales with the canopy:
    /// - prior: |W̃| up to 0.2 V0 (the paper's bound, eq. 107) → 0.15 V0 per axis; airspeed factor
    ///   5 % (mass 10 % gives 4.9 %);
    /// - wind error drift: 0.01 V0 per √s per axis (a 0.2 V0 error turning by ~3° per √s);
    /// - angle errors: Table 3's 2°, correlated over [`ANGLE_CORRELATION_S`];
    /// - the rest of the measurement error: 0.05 V0 (0.46 m/s for Parafoil 1) per axis, correlated
    ///   over [`MEASUREMENT_CORRELATION_S`] (the GPS's 0.1 m/s, and the tracking loop's transients
    ///   the first-order lag model misses), as a white density σ²·τ_c. Steady-state time constant
    ///   of the wind states √(noise_psd / drift_psd) = 5·√10 ≈ 16 s.
    ///
    /// and for the vertical channel ([`WindEstimator::update_sink`]):
    /// - glide-slope factor: 7 % (eq. 106's 5 % on C_L and on C_D, independent: √2 × 5 %);
    /// - measurement error: 0.01 V0 (0.09 m/s for Parafoil 1, 2 % of its sink rate) correlated
    ///   over [`MEASUREMENT_CORRELATION_S`]: the bank and brake transients the lag model misses
    ///   (Table 3's altitude error, a 0.5 m bias over a 60 s correlation, is less over a
    ///   descent; the white part cancels in the sum of height differences). After 30 s of
    ///   descent q is known to about 1.5 % of Parafoil 1's sink rate.
    pub fn for_airspeed(airspeed: f64, wind_bound: f64) -> Self {
        let v0 = airspeed;
        let drift = 0.01 * v0;
        let noise = 0.05 * v0;
        let sink_noise = 0.01 * v0;
        Self {
            prior_wind_sigma: 0.15 * v0,
            prior_scale_sigma: 0.05,
            drift_psd: drift * drift,
            scale_drift_psd: 1e-6,
            angle_sigma: ANGLE_SIGMA_DEG.to_radians(),
            angle_correlation_s: ANGLE_CORRELATION_S,
            noise_psd: noise * noise * MEASUREMENT_CORRELATION_S,
            prior_glide_sigma: 0.07,
            sink_noise_psd: sink_noise * sink_noise * MEASUREMENT_CORRELATION_S,
            wind_bound,
            scale_bound: 0.3,
        }
    }

    /// The wind states' steady-state time constant, √(noise_psd / drift_psd), s.
    pub fn time_constant(&self) -> f64 {
        libm::sqrt(self.noise_psd / self.drift_psd)
    }
}

/// The filter: state (W̃_n, W̃_e, s, δψ, δχ, q) and its covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindEstimator {
    tuning: WindEstimateTuning,
    state: [f64; N],
    covariance: [[f64; N]; N],
}

/// `v` turned 90° clockwise in (north, east): the derivative of |v|·(cos ψ, sin ψ) by ψ.
fn turned(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

impl WindEstimator {
    /// The filter at its prior: no wind error, nominal airspeed, no angle error.
    pub fn new(tuning: WindEstimateTuning) -> Self {
        let mut covariance = [[0.0; N]; N];
        let w = tuning.prior_wind_sigma * tuning.prior_wind_sigma;
        let a = tuning.angle_sigma * tuning.angle_sigma;
        let scale = tuning.prior_scale_sigma * tuning.prior_scale_sigma;
        let glide = tuning.prior_glide_sigma * tuning.prior_glide_sigma;
        let diagonal = [w, w, scale, a, a, scale + glide];
        for (i, d) in diagonal.into_iter().enumerate() {
            covariance[i][i] = d;
        }
        // q = s + g: a mass error moves both (module docs).
        covariance[2][SINK] = scale;
        covariance[SINK][2] = scale;
        Self {
            tuning,
            state: [0.0; N],
            covariance,
        }
    }

    /// The wind error estimate W̃ (north, east), m/s.
    pub fn wind_error(&self) -> DVec2 {
        DVec2::new(self.state[0], self.state[1])
    }

    /// The airspeed factor estimate s (the canopy flies at (1 + s) × the nominal airspeed).
    pub fn airspeed_factor(&self) -> f64 {
        self.state[2]
    }

    /// The sink-rate factor estimate q (the canopy sinks at (1 + q) × the nominal rate).
    pub fn sink_factor(&self) -> f64 {
        self.state[SINK]
    }

    /// 1σ of the sink-rate factor estimate.
    pub fn sink_factor_sigma(&self) -> f64 {
        libm::sqrt(self.covariance[SINK][SINK])
    }

    /// 1σ of the airspeed factor estimate.
    pub fn airspeed_factor_sigma(&self) -> f64 {
        libm::sqrt(self.covariance[2][2])
    }

    /// Whether the wind error estimate is at least `sigmas` of its 1σ
    /// ([`WindEstimator::wind_sigma`]).
    pub fn wind_error_significant(&self, sigmas: f64) -> bool {
        self.wind_error().length() >= sigmas * self.wind_sigma()
    }

    /// Whether the filter finds a model error: the wind error significant
    /// ([`WindEstimator::wind_error_significant`]), or the airspeed factor at least `sigmas` of
    /// its own 1σ.
    pub fn model_error_significant(&self, sigmas: f64) -> bool {
        self.wind_error_significant(sigmas)
            || libm::fabs(self.airspeed_factor()) >= sigmas * self.airspeed_factor_sigma()
    }

    /// The estimated heading and ground-track angle errors (δψ, δχ), radians.
    pub fn angle_errors(&self) -> (f64, f64) {
        (self.state[3], self.state[4])
    }

    /// 1σ of the wind error estimate per axis (the larger of the two), m/s.
    pub fn wind_sigma(&self) -> f64 {
        libm::sqrt(self.covariance[0][0].max(self.covariance[1][1]))
    }

    /// One cycle: propagate over `dt` seconds, then update with `residual` = measured ground
    /// velocity `ground` − a priori wind − `air` (the expected horizontal air velocity along the
    /// measured heading), all (north, east) m/s. A non-finite input or `dt` ≤ 0 leaves the filter
    /// as it was. Returns whether the covariance was propagated over `dt` (what
    /// [`WindEstimator::update_sink`] of the same cycle needs).
    pub fn update(&mut self, dt: f64, residual: DVec2, air: DVec2, ground: DVec2) -> bool {
        let finite = [residual, air, ground]
            .iter()
            .all(|v| v.x.is_finite() && v.y.is_finite());
        if !finite || !dt.is_finite() || dt <= 0.0 {
            return false;
        }
        let t = &self.tuning;
        let p = &mut self.covariance;
        // Predict: the random walks add diffusion × dt; the Gauss–Markov angles decay by
        // φ = e^(−dt/T) and take σ²(1 − φ²) (their stationary variance is kept).
        let phi = libm::exp(-dt / t.angle_correlation_s);
        let decay = [1.0, 1.0, 1.0, phi, phi, 1.0];
        for (i, row) in p.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v *= decay[i] * decay[j];
            }
        }
        let angle_q = t.angle_sigma * t.angle_sigma * (1.0 - phi * phi);
        let q = [
            t.drift_psd * dt,
            t.drift_psd * dt,
            t.scale_drift_psd * dt,
            angle_q,
            angle_q,
            t.scale_drift_psd * dt,
        ];
        for (i, qi) in q.into_iter().enumerate() {
            p[i][i] += qi;
        }
        self.state[3] *= phi;
        self.state[4] *= phi;
        // Update: H (2×N) from the measurement model; R = noise_psd / dt per axis (white noise
        // of density noise_psd sampled every dt).
        let (a_perp, v_perp) = (turned(air), turned(ground));
        let h = [
            [1.0, 0.0, air.x, -a_perp.x, v_perp.x, 0.0],
            [0.0, 1.0, air.y, -a_perp.y, v_perp.y, 0.0],
        ];
        let r = t.noise_psd / dt;
        // P Hᵀ (N×2).
        let mut pht = [[0.0; 2]; N];
        for (i, row) in pht.iter_mut().enumerate() {
            for (j, out) in row.iter_mut().enumerate() {
                *out = (0..N).map(|k| p[i][k] * h[j][k]).sum();
            }
        }
        // S = H P Hᵀ + R (2×2) and its inverse.
        let mut s = [[0.0; 2]; 2];
        for (i, row) in s.iter_mut().enumerate() {
            for (j, out) in row.iter_mut().enumerate() {
                *out = (0..N).map(|k| h[i][k] * pht[k][j]).sum();
            }
        }
        s[0][0] += r;
        s[1][1] += r;
        let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
        if !(det.is_finite() && det > 0.0) {
            // Propagated, not updated.
            return true;
        }
        let s_inv = [
            [s[1][1] / det, -s[0][1] / det],
            [-s[1][0] / det, s[0][0] / det],
        ];
        // K = P Hᵀ S⁻¹ (N×2).
        let mut k = [[0.0; 2]; N];
        for (i, row) in k.iter_mut().enumerate() {
            for (j, out) in row.iter_mut().enumerate() {
                *out = pht[i][0] * s_inv[0][j] + pht[i][1] * s_inv[1][j];
            }
        }
        let x = &mut self.state;
        let predicted = |row: &[f64; N]| -> f64 { (0..N).map(|m| row[m] * x[m]).sum() };
        let innovation = [residual.x - predicted(&h[0]), residual.y - predicted(&h[1])];
        for (xi, ki) in x.iter_mut().zip(k.iter()) {
            *xi += ki[0] * innovation[0] + ki[1] * innovation[1];
        }
        // P ← (I − K H) P, then symmetrised (rounding).
        let mut next = [[0.0; N]; N];
        for (i, row) in next.iter_mut().enumerate() {
            for (j, out) in row.iter_mut().enumerate() {
                let ikh = |m: usize| {
                    f64::from(u8::from(i == m)) - (k[i][0] * h[0][m] + k[i][1] * h[1][m])
                };
                *out = (0..N).map(|m| ikh(m) * p[m][j]).sum();
            }
        }
        for (i, row) in p.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = 0.5 * (next[i][j] + next[j][i]);
            }
        }
        self.bound_state();
        true
    }

    /// Bounds: |W̃| onto the bound, s and q into ±scale_bound.
    fn bound_state(&mut self) {
        let (t, x) = (&self.tuning, &mut self.state);
        let size = libm::sqrt(x[0] * x[0] + x[1] * x[1]);
        if size > t.wind_bound && size > 0.0 {
            x[0] *= t.wind_bound / size;
            x[1] *= t.wind_bound / size;
        }
        x[2] = x[2].clamp(-t.scale_bound, t.scale_bound);
        x[SINK] = x[SINK].clamp(-t.scale_bound, t.scale_bound);
    }

    /// The vertical channel: `descent_rate`, the descent rate the navigation's heights give over
    /// the last `dt` seconds (m/s, positive down), against `predicted_sink`, the nominal model's
    /// over the same time at the guidance's bank and brake. A scalar update of q (and, through
    /// the prior's coupling, of s; module docs). Call it after [`WindEstimator::update`] of the
    /// same cycle, which has propagated the covariance over `dt`. Non-finite inputs, `dt` ≤ 0 or
    /// `predicted_sink` ≤ 0 leave the filter as it was.
    pub fn update_sink(&mut self, dt: f64, descent_rate: f64, predicted_sink: f64) {
        if !(dt.is_finite() && descent_rate.is_finite() && predicted_sink.is_finite())
            || dt <= 0.0
            || predicted_sink <= 0.0
        {
            return;
        }
        let t = &self.tuning;
        let p = &mut self.covariance;
        let r = t.sink_noise_psd / dt;
        // H = predicted_sink · e_q: P Hᵀ is column q of P times it.
        let pht: [f64; N] = core::array::from_fn(|i| p[i][SINK] * predicted_sink);
        let s = pht[SINK] * predicted_sink + r;
        if !(s.is_finite() && s > 0.0) {
            return;
        }
        let innovation = descent_rate - predicted_sink * (1.0 + self.state[SINK]);
        let k: [f64; N] = core::array::from_fn(|i| pht[i] / s);
        for (xi, ki) in self.state.iter_mut().zip(k.iter()) {
            *xi += ki * innovation;
        }
        // P ← P − (P Hᵀ)(P Hᵀ)ᵀ / S: symmetric bit for bit (the product commutes).
        for (i, row) in p.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v -= pht[i] * pht[j] / s;
            }
        }
        self.bound_state();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::wind_error::Gaussian;
    use rand_chacha::ChaCha8Rng;
    use rand_core::SeedableRng;

    const V0: f64 = 9.27;
    const DT: f64 = 0.1;

    fn tuning() -> WindEstimateTuning {
        WindEstimateTuning::for_airspeed(V0, 0.3 * V0)
    }

    /// What the canopy does and what the sensors get wrong, per second flown.
    struct Truth<'a> {
        heading: &'a dyn Fn(f64) -> f64,
        wind: &'a dyn Fn(f64) -> DVec2,
        scale: f64,
        /// 1σ of a 10 s Gauss–Markov heading error, radians (0: none).
        heading_error: f64,
        /// 1σ of white noise on the GPS velocity per axis, m/s.
        noise: f64,
    }

    /// Flies `seconds` at 10 Hz (a priori wind zero): each cycle the measured heading is the true
    /// one plus the heading error, the GPS velocity the true ground velocity plus noise; the
    /// filter gets the residual the guidance forms. Returns the filter and the RMS wind-estimate
    /// error after the first `settle` seconds.
    fn fly(f: &mut WindEstimator, truth: &Truth, seconds: f64, settle: f64, seed: u64) -> f64 {
        let mut g = Gaussian::new(ChaCha8Rng::seed_from_u64(seed));
        let phi = libm::exp(-DT / ANGLE_CORRELATION_S);
        let mut err = truth.heading_error * g.normal();
        let (mut sum, mut n) = (0.0, 0);
        for i in 0..(seconds / DT) as usize {
            let t = i as f64 * DT;
            err = phi * err + truth.heading_error * libm::sqrt(1.0 - phi * phi) * g.normal();
            let psi = (truth.heading)(t);
            let (s, c) = libm::sincos(psi);
            let ground = (truth.wind)(t) + DVec2::new(c, s) * V0 * (1.0 + truth.scale);
            let measured = ground + DVec2::new(g.normal(), g.normal()) * truth.noise;
            let (sm, cm) = libm::sincos(psi + err);
            let air = DVec2::new(cm, sm) * V0;
            f.update(DT, measured - air, air, measured);
            if t >= settle {
                sum += (f.wind_error() - (truth.wind)(t)).length_squared();
                n += 1;
            }
        }
        libm::sqrt(sum / n.max(1) as f64)
    }

    fn straight(_: f64) -> f64 {
        0.3
    }

    #[test]
    fn time_constant_is_about_sixteen_seconds() {
        let tc = tuning().time_constant();
        assert!(
            (tc - 5.0 * libm::sqrt(MEASUREMENT_CORRELATION_S)).abs() < 1e-9,
            "{tc}"
        );
    }

    #[test]
    fn converges_to_a_constant_wind_error_within_seconds() {
        // The bound's error (0.2 V0) across the heading, nominal canopy, straight flight, no
        // noise: within 10 s most of it (the 60 s low-pass had 1 − e^(−10/60) = 15 %), within a
        // minute all but a few per cent.
        let w = DVec2::new(-0.2 * V0 * libm::sin(0.3), 0.2 * V0 * libm::cos(0.3));
        let truth = Truth {
            heading: &straight,
            wind: &|_| w,
            scale: 0.0,
            heading_error: 0.0,
            noise: 0.0,
        };
        let mut f = WindEstimator::new(tuning());
        fly(&mut f, &truth, 10.0, 0.0, 1);
        let got = f.wind_error();
        assert!(got.dot(w) / w.length_squared() > 0.6, "{got} of {w}");
        fly(&mut f, &truth, 50.0, 0.0, 1);
        assert!(
            (f.wind_error() - w).length() < 0.05 * w.length(),
            "{}",
            f.wind_error()
        );
    }

    #[test]
    fn turns_separate_the_airspeed_factor_from_the_wind() {
        // A canopy 5 % fast and a 1.5 m/s error from the south-west, turning a full circle every
        // 40 s, GPS noise 0.3 m/s: both come out, the factor within 1 % and the wind within
        // 0.2 m/s.
        let w = DVec2::new(1.0, 1.1);
        let truth = Truth {
            heading: &|t| core::f64::consts::TAU * t / 40.0,
            wind: &|_| w,
            scale: 0.05,
            heading_error: 0.0,
            noise: 0.3,
        };
        let mut f = WindEstimator::new(tuning());
        fly(&mut f, &truth, 120.0, 0.0, 2);
        assert!(
            (f.airspeed_factor() - 0.05).abs() < 0.01,
            "{}",
            f.airspeed_factor()
        );
        assert!((f.wind_error() - w).length() < 0.2, "{}", f.wind_error());
        // Flying straight the two are one direction: the filter cannot tell them apart (what it
        // books as wind along the heading plus the factor's share is the 5 %).
        let truth = Truth {
            heading: &|_| 0.0,
            wind: &|_| DVec2::ZERO,
            ..truth
        };
        let mut f = WindEstimator::new(tuning());
        fly(
            &mut f,
            &Truth {
                noise: 0.0,
                ..truth
            },
            120.0,
            0.0,
            2,
        );
        let apparent = f.wind_error().x + V0 * f.airspeed_factor();
        assert!((apparent - 0.05 * V0).abs() < 0.02, "{apparent}");
    }

    #[test]
    fn a_model_error_is_significant_once_learnt_and_noise_is_not() {
        // At the prior nothing is found; no error with GPS noise and a slow turn: still nothing
        // (what `stay_near_gate` reads); the bound's wind error is found within a minute, a
        // canopy 5 % fast and turning within two (after one minute the factor is 0.041 at σ
        // 0.021: not yet 2σ).
        let circling = |t: f64| core::f64::consts::TAU * t / 40.0;
        let none = Truth {
            heading: &circling,
            wind: &|_| DVec2::ZERO,
            scale: 0.0,
            heading_error: 0.0,
            noise: 0.1,
        };
        let mut f = WindEstimator::new(tuning());
        assert!(!f.model_error_significant(2.0));
        fly(&mut f, &none, 60.0, 0.0, 4);
        assert!(
            !f.model_error_significant(2.0),
            "{} {}",
            f.wind_error(),
            f.airspeed_factor()
        );
        let w = DVec2::new(0.0, 0.2 * V0);
        let mut f = WindEstimator::new(tuning());
        fly(
            &mut f,
            &Truth {
                wind: &|_| w,
                ..none
            },
            60.0,
            0.0,
            4,
        );
        assert!(f.model_error_significant(2.0), "{}", f.wind_error());
        let mut f = WindEstimator::new(tuning());
        fly(
            &mut f,
            &Truth {
                scale: 0.05,
                ..none
            },
            120.0,
            0.0,
            4,
        );
        assert!(
            f.model_error_significant(2.0),
            "{} {}",
            f.airspeed_factor(),
            f.airspeed_factor_sigma()
        );
        assert!(
            f.wind_error().length() < 2.0 * f.wind_sigma(),
            "the 5 % is not read as wind"
        );
    }

    #[test]
    fn heading_errors_are_not_read_as_wind() {
        // No wind error, Table 3's 2° heading error wandering over 10 s, a slow turn: the angle
        // states take part of it, and the wind estimate's RMS error is about a sixth below what
        // the same filter without them (angle σ ≈ 0) makes of it (0.17 against 0.20 m/s).
        let truth = Truth {
            heading: &|t| 0.02 * t,
            wind: &|_| DVec2::ZERO,
            scale: 0.0,
            heading_error: ANGLE_SIGMA_DEG.to_radians(),
            noise: 0.1,
        };
        let (mut with, mut without) = (0.0, 0.0);
        for seed in 0..10 {
            let mut f = WindEstimator::new(tuning());
            with += fly(&mut f, &truth, 150.0, 20.0, seed);
            let mut g = WindEstimator::new(WindEstimateTuning {
                angle_sigma: 1e-6,
                ..tuning()
            });
            without += fly(&mut g, &truth, 150.0, 20.0, seed);
        }
        assert!(with < 0.9 * without, "with {with} without {without}");
        assert!(with / 10.0 < 0.2, "{}", with / 10.0);
    }

    #[test]
    fn noise_is_averaged_and_the_estimate_is_unbiased() {
        // Zero truth, 0.5 m/s white noise per axis at 10 Hz: each estimate within 0.2 m/s, their
        // mean over seeds near zero.
        let truth = Truth {
            heading: &|t| 0.05 * t,
            wind: &|_| DVec2::ZERO,
            scale: 0.0,
            heading_error: 0.0,
            noise: 0.5,
        };
        let mut sum = DVec2::ZERO;
        for seed in 0..20 {
            let mut f = WindEstimator::new(tuning());
            fly(&mut f, &truth, 120.0, 0.0, seed);
            assert!(f.wind_error().length() < 0.2, "{}", f.wind_error());
            sum += f.wind_error();
        }
        assert!((sum / 20.0).length() < 0.05, "{}", sum / 20.0);
    }

    #[test]
    fn follows_a_wind_error_that_turns() {
        // The bound's error turning at 1°/s (the walk's 3°/√s over a minute is ~23°): the
        // estimate lags, by 0.89 m/s RMS over the second minute; under half of what a 60 s
        // low-pass lags by (1°/s × 60 s of 1.85 m/s ≈ 1.9 m/s).
        let turning = |t: f64| {
            let d = t.to_radians();
            DVec2::new(libm::cos(d), libm::sin(d)) * 0.2 * V0
        };
        let truth = Truth {
            heading: &|t| 0.03 * t,
            wind: &turning,
            scale: 0.0,
            heading_error: 0.0,
            noise: 0.0,
        };
        let mut f = WindEstimator::new(tuning());
        let rms = fly(&mut f, &truth, 120.0, 60.0, 3);
        assert!(rms < 0.95, "{rms}");
    }

    #[test]
    fn bounds_and_bad_inputs() {
        let mut f = WindEstimator::new(tuning());
        let air = DVec2::new(V0, 0.0);
        for _ in 0..1000 {
            f.update(0.1, DVec2::new(50.0, 0.0), air, air);
        }
        assert!(f.wind_error().length() <= 0.3 * V0 + 1e-9);
        assert!(f.airspeed_factor().abs() <= 0.3 + 1e-12);
        let before = f;
        f.update(f64::NAN, DVec2::ZERO, air, air);
        f.update(0.1, DVec2::new(f64::INFINITY, 0.0), air, air);
        f.update(0.0, DVec2::ZERO, air, air);
        f.update(0.1, DVec2::ZERO, DVec2::new(f64::NAN, 0.0), air);
        f.update(0.1, DVec2::ZERO, air, DVec2::new(0.0, f64::NEG_INFINITY));
        assert_eq!(f, before);
        assert!(f.wind_sigma() > 0.0 && f.angle_errors().0.is_finite());
        // The vertical channel: bounded, and bad inputs change nothing.
        for _ in 0..1000 {
            f.update_sink(0.1, 40.0, 4.0);
        }
        assert!(f.sink_factor().abs() <= 0.3 + 1e-12);
        let before = f;
        f.update_sink(f64::NAN, 4.0, 4.0);
        f.update_sink(0.1, f64::INFINITY, 4.0);
        f.update_sink(0.0, 4.0, 4.0);
        f.update_sink(0.1, 4.0, 0.0);
        f.update_sink(0.1, 4.0, -1.0);
        assert_eq!(f, before);
    }

    /// Nominal straight sink rate of the tests' canopy (L/D 2.5), m/s.
    const SINK: f64 = V0 / 2.5;

    /// Flies `seconds` straight north at 10 Hz, no wind error: the canopy flies `scale` × V0 too
    /// fast and sinks `sink_scale` × its sink rate too fast; the measured height carries Table
    /// 3's white noise (0.15 m) and a bias growing from 0 to `bias` m over the flight;
    /// `vertical` feeds the vertical channel.
    fn fly_down(
        f: &mut WindEstimator,
        seconds: f64,
        (scale, sink_scale, bias): (f64, f64, f64),
        vertical: bool,
    ) {
        let mut g = Gaussian::new(ChaCha8Rng::seed_from_u64(9));
        let air = DVec2::new(V0, 0.0);
        let ground = air * (1.0 + scale);
        let (mut height, mut last) = (360.0, f64::NAN);
        for i in 0..(seconds / DT) as usize {
            height -= SINK * (1.0 + sink_scale) * DT;
            let measured = height + bias * (i as f64 * DT / seconds) + 0.15 * g.normal();
            f.update(DT, ground - air, air, ground);
            if vertical && last.is_finite() {
                f.update_sink(DT, (last - measured) / DT, SINK);
            }
            last = measured;
        }
    }

    #[test]
    fn the_sink_factor_is_learnt_from_the_heights_within_half_a_minute() {
        // A canopy sinking 6 % fast, straight flight, Table 3's altitude noise: within 30 s q is
        // 0.06 to within 0.5 %. With the altitude bias running up to Table 3's bound (1.7 m)
        // over those 30 s — far faster than the navigation model's 60 s, 0.5 m bias — the
        // measured descent is 1.7 m short of 111 m, 1.5 %: q to within 2 %. Nothing is known
        // at the prior, and without vertical updates (and no airspeed error for the coupling to
        // carry over) the sixth state stays there.
        let mut f = WindEstimator::new(tuning());
        assert_eq!(f.sink_factor(), 0.0);
        let prior = f.sink_factor_sigma();
        fly_down(&mut f, 30.0, (0.0, 0.06, 0.0), true);
        assert!(
            (f.sink_factor() - 0.06).abs() < 0.005,
            "{}",
            f.sink_factor()
        );
        assert!(
            f.sink_factor_sigma() < 0.2 * prior,
            "{}",
            f.sink_factor_sigma()
        );
        let mut f = WindEstimator::new(tuning());
        fly_down(&mut f, 30.0, (0.0, 0.06, 1.7), true);
        assert!((f.sink_factor() - 0.06).abs() < 0.02, "{}", f.sink_factor());
        let mut f = WindEstimator::new(tuning());
        fly_down(&mut f, 30.0, (0.0, 0.06, 0.0), false);
        assert_eq!(f.sink_factor(), 0.0);
    }

    #[test]
    fn a_measured_sink_factor_moves_the_airspeed_factor_in_straight_flight() {
        // A heavy canopy (5 % fast and 5 % quick to sink, the glide unchanged) flying straight:
        // the horizontal channel alone cannot tell the 5 % from a wind along the heading, the
        // vertical one can, and the prior's coupling (q = s + g) carries it over to s — about
        // σ_s² / (σ_s² + σ_g²) = 0.34 of it from q alone, more with the horizontal channel.
        let mut alone = WindEstimator::new(tuning());
        fly_down(&mut alone, 60.0, (0.05, 0.05, 0.0), false);
        let mut both = WindEstimator::new(tuning());
        fly_down(&mut both, 60.0, (0.05, 0.05, 0.0), true);
        assert!(
            (both.sink_factor() - 0.05).abs() < 0.01,
            "{}",
            both.sink_factor()
        );
        assert!(
            both.airspeed_factor() > alone.airspeed_factor() + 0.01,
            "{} against {}",
            both.airspeed_factor(),
            alone.airspeed_factor()
        );
        assert!(
            both.airspeed_factor() < 0.05 + 0.005,
            "{}",
            both.airspeed_factor()
        );
        // What is booked as wind plus the factor's share is still the 5 % along the heading.
        let apparent = both.wind_error().x + V0 * both.airspeed_factor();
        assert!((apparent - 0.05 * V0).abs() < 0.02, "{apparent}");
    }
}
