//! The landing heading fence ([`crate::guidance::variant::Additions::landing_heading_fence`], a
//! departure from the paper): in the last seconds of the descent, the bank command is limited so
//! that the heading the canopy lands on stays within [`LANDING_HEADING_LIMIT`] of the required
//! final heading (into the surface wind).
//!
//! Why: when η goes negative near the ground the paper homes on the target (Sec. IV step 4d)
//! whatever the heading, and a tracker that is still correcting cross-track in the last seconds
//! can turn the canopy away from the wind. Both land downwind or crosswind at two to three times
//! the ground speed of a landing into the wind (the experiment's p1-all drops that landed more
//! than 90° off touched down at 9.8–12.5 m/s over the ground against 5.3 m/s on average). An
//! airdrop planner takes a few metres more miss over a downwind landing.
//!
//! The fence works on the prediction "the commanded turn rate held until touchdown": with t_go
//! the time to touchdown at the commanded bank's sink rate and Δψ the heading's angle to the
//! required one, it allows the turn rates ψ̇ with |Δψ + ψ̇ (t_go − τ_σ)| ≤ limit (the bank
//! reaches its command after about τ_σ, eq. 7) and clamps the command's turn rate (eq. 19) into
//! that interval. It acts only while t_go is within the time of a turn from 180° off to the limit
//! at the planning turn rate plus two bank lags: earlier, any heading can still be turned onto the
//! fence, and a held-rate prediction over a long time to go would forbid the plan's own turns.
//! Outside the fence the command is returned unchanged, bit for bit.

use crate::frames::GRAVITY;
use crate::model::canopy::Performance;

/// Largest angle between the landing heading and the required one the fence allows, radians
/// (80°: 10° short of a crosswind landing, room for the bank lag and the heading's noise).
pub const LANDING_HEADING_LIMIT: f64 = 80.0 * core::f64::consts::PI / 180.0;

/// Most miss the fence may cost, m: its predicted cost is the landing's move between the fenced
/// and the unfenced headings (about V δ t / 2 for headings that part by δ over t seconds). A
/// fence that would cost more is not put up (it is again next cycle, nearer the ground, where
/// the same heading costs less). Chosen on seed 3 of the experiment among 12, 25 and 50 m and
/// none: 25 m brought every P1 lat+lon cell to no landing more than 90° off at 0.01 m of mean
/// miss or less; without a budget P2's strong-wind drops were turned into the wind 20 s up and
/// blown back by up to 380 m.
pub const LANDING_FENCE_MISS_BUDGET: f64 = 25.0;

/// With [`crate::guidance::variant::Additions::landing_fence_radius_budget`] and brake, the
/// fence's miss budget in turn radii at the planning limit (when more than
/// [`LANDING_FENCE_MISS_BUDGET`]): at sea level Parafoil 1 about 61 m, Parafoil 2 about 360 m.
/// The same correction costs a slow-turning canopy far more metres (Parafoil 2's fence window
/// is 16.5 s against Parafoil 1's 6.2 s, at twice the airspeed), and 25 m let Parafoil 2's
/// homing plans land crosswind or downwind. Chosen on seeds 3, 5, 11 and 13 of the experiment
/// (P2 lat+lon, 4,000 drops; seeds 1 and 7 are the report's) among budgets of 25, 50, 100, 200
/// and 400 m, none, and 3, 4 and 6 turn radii: landings more than 90° off 8 → 7 / 6 / 3 / 1,
/// none 1, radii 1 / 1 / 1, mean miss 11.46 → 11.49 / 11.56 / 11.69 / 11.99 m, none 12.00 m,
/// radii 11.89 / 12.00 / 12.00 m; every P1 lat+lon cell of seed 3 the same at three radii.
/// Lateral-only (no brake) the budget stays [`LANDING_FENCE_MISS_BUDGET`]: its heading goal is
/// the median, and there three radii cost the P1 cells 0.01–0.07 m.
pub const LANDING_FENCE_BUDGET_RADII: f64 = 3.0;

/// The fence's miss budget, m: [`LANDING_FENCE_MISS_BUDGET`], or with `in_radii` (the
/// addition, with brake) the larger of it and [`LANDING_FENCE_BUDGET_RADII`] × `min_radius`
/// (the planner's turn radius at the planning limit, m: the guidance passes its current plan's,
/// at that plan's density and canopy factors). A radius that is no finite number gives the
/// metres alone: an infinite radius (a canopy that cannot bank) must not lift the cost limit.
pub fn miss_budget(min_radius: f64, in_radii: bool) -> f64 {
    let radii = LANDING_FENCE_BUDGET_RADII * min_radius;
    if in_radii && radii.is_finite() && radii > LANDING_FENCE_MISS_BUDGET {
        radii
    } else {
        LANDING_FENCE_MISS_BUDGET
    }
}

/// Shortest time the prediction is spread over, s (keeps the allowed rate finite at touchdown).
const MIN_PREDICTION_TIME: f64 = 0.2;

/// The time to touchdown within which the fence acts, s: a turn from 180° off to the limit at
/// `perf`'s planning turn rate, plus two bank lags `bank_lag` (τ_σ).
pub fn fence_window(perf: &Performance, bank_lag: f64) -> f64 {
    (core::f64::consts::PI - LANDING_HEADING_LIMIT) / perf.max_turn_rate + 2.0 * bank_lag
}

/// `bank` (the tracker's or homing's command, radians, positive right) with the fence applied,
/// at height `height` (m above the target) with the heading `heading_off` (radians, wrapped to
/// (−π, π], positive right of the required heading). `perf` is the planning model at the
/// current density, `max_bank` the command limit, `bank_lag` τ_σ. Returns `bank` itself when
/// the fence does not act (far from the ground, or the predicted landing heading inside it).
pub fn fenced_bank(
    bank: f64,
    heading_off: f64,
    height: f64,
    perf: &Performance,
    max_bank: f64,
    bank_lag: f64,
    miss_budget: f64,
) -> f64 {
    let airspeed = perf.airspeed(bank);
    let glide_angle = perf.glide_angle(bank);
    let sink = -airspeed * libm::sin(glide_angle);
    if !(height > 0.0 && sink > 0.0 && heading_off.is_finite() && bank.is_finite()) {
        return bank;
    }
    let time_to_go = height / sink;
    if time_to_go > fence_window(perf, bank_lag) {
        return bank;
    }
    let prediction_time = (time_to_go - bank_lag).max(MIN_PREDICTION_TIME);
    let low = (-LANDING_HEADING_LIMIT - heading_off) / prediction_time;
    let high = (LANDING_HEADING_LIMIT - heading_off) / prediction_time;
    let rate = perf.turn_rate(bank);
    if rate >= low && rate <= high {
        return bank;
    }
    let wanted = rate.clamp(low, high);
    // What the fence costs: the two headings part linearly over the prediction time, by δ at
    // touchdown, so the landing moves by about V δ t / 2 (small angles; δ at most π).
    let parting = libm::fabs(rate - wanted) * prediction_time;
    let horizontal = airspeed * libm::cos(glide_angle);
    let cost = horizontal * parting.min(core::f64::consts::PI) * prediction_time / 2.0;
    if !cost.is_finite() || cost > miss_budget {
        return bank;
    }
    // ψ̇ = g tan σ / V (eq. 19), with V at the commanded bank (eq. 22's change of V with σ is
    // small next to the fence's 10° of room).
    libm::atan(wanted * airspeed / GRAVITY).clamp(-max_bank, max_bank)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::deg_to_rad;

    fn p1() -> (Performance, f64, f64) {
        let canopy = crate::scenario::canopy::Preset::Parafoil1.canopy();
        let perf = canopy.performance(1.225);
        let full = canopy.performance_with_fraction(1.225, 1.0);
        (perf, full.max_bank, canopy.bank_time_constant)
    }

    #[test]
    fn far_from_the_ground_the_command_is_untouched() {
        let (perf, max_bank, lag) = p1();
        let window = fence_window(&perf, lag);
        assert!(window > 2.0 * lag && window < 30.0, "{window}");
        for off in [-3.0, -1.5, 0.0, 1.5, 3.0] {
            for bank in [-0.5, -0.1, 0.0, 0.2, 0.5] {
                let h = perf.sink_rate(bank) * window * 1.01;
                let fenced = fenced_bank(bank, off, h, &perf, max_bank, lag, f64::INFINITY);
                assert_eq!(
                    fenced.to_bits(),
                    f64::to_bits(bank),
                    "off {off} bank {bank}"
                );
            }
        }
    }

    #[test]
    fn near_the_ground_a_turn_away_from_the_wind_is_cut_back_to_the_limit() {
        let (perf, max_bank, lag) = p1();
        // A right turn, 3 s to go, 60° right of the required heading: the held rate lands far
        // past 80°.
        let bank = 0.4;
        let h = perf.sink_rate(bank) * 3.0;
        let off = deg_to_rad(60.0);
        let fenced = fenced_bank(bank, off, h, &perf, max_bank, lag, f64::INFINITY);
        assert!(fenced < bank && fenced > 0.0, "{fenced}");
        // The cut-back rate lands on the limit: Δψ + ψ̇ (t_go − τ_σ) = 80°, to the model's
        // change of airspeed with bank (the fence uses V at the commanded bank).
        let t = h / perf.sink_rate(bank) - lag;
        let landed = off + perf.turn_rate(fenced) * t;
        assert!(
            (rad_deg(landed) - 80.0).abs() < 1.0,
            "lands {:.2}°",
            rad_deg(landed)
        );
        // The same turn toward the required heading is left alone.
        let mirrored = fenced_bank(bank, -off, h, &perf, max_bank, lag, f64::INFINITY);
        assert_eq!(mirrored.to_bits(), f64::to_bits(bank));
    }

    #[test]
    fn beyond_the_limit_near_the_ground_the_fence_turns_back_toward_the_wind() {
        let (perf, max_bank, lag) = p1();
        // Homing straight (no bank) 111° left of the required heading with 4 s to go.
        let off = deg_to_rad(-111.0);
        let h = perf.sink_rate(0.0) * 4.0;
        let fenced = fenced_bank(0.0, off, h, &perf, max_bank, lag, f64::INFINITY);
        assert!(
            fenced > 0.0,
            "turns right, toward the required heading: {fenced}"
        );
        let needed = (deg_to_rad(-80.0) - off) / (4.0 - lag);
        assert!(
            (perf.turn_rate(fenced) - needed).abs() < 0.02 * needed,
            "{fenced}"
        );
        // At touchdown with nothing left the command saturates at the limit bank, not beyond.
        let last = fenced_bank(
            0.0,
            deg_to_rad(-170.0),
            0.01,
            &perf,
            max_bank,
            lag,
            f64::INFINITY,
        );
        assert_eq!(last, max_bank);
    }

    #[test]
    fn a_fence_that_costs_more_than_the_budget_is_not_put_up() {
        let (perf, max_bank, lag) = p1();
        // Homing straight 140° left of the required heading with 5 s to go: bringing the landing
        // heading to 80° parts the two paths by 60°, about V · 1.05 rad · 4.5 s / 2 ≈ 20 m.
        let off = deg_to_rad(-140.0);
        let h = perf.sink_rate(0.0) * 5.0;
        let v = perf.airspeed(0.0) * libm::cos(perf.glide_angle(0.0));
        let cost = v * deg_to_rad(60.0) * (5.0 - lag) / 2.0;
        assert!(cost > 10.0 && cost < 40.0, "{cost}");
        let fenced = fenced_bank(0.0, off, h, &perf, max_bank, lag, cost * 1.01);
        assert!(
            fenced > 0.0,
            "within the budget: turns toward the wind, {fenced}"
        );
        let kept = fenced_bank(0.0, off, h, &perf, max_bank, lag, cost * 0.99);
        assert_eq!(
            kept.to_bits(),
            0f64.to_bits(),
            "over the budget: homing kept"
        );
        // Nearer the ground the same heading costs less: the fence goes up once it is cheap.
        let later = fenced_bank(0.0, off, h * 0.5, &perf, max_bank, lag, cost * 0.99);
        assert!(later > 0.0, "{later}");
    }

    #[test]
    fn bad_inputs_leave_the_command_alone() {
        let (perf, max_bank, lag) = p1();
        for (bank, off, h) in [
            (0.1, f64::NAN, 5.0),
            (0.1, 0.5, 0.0),
            (0.1, 0.5, -1.0),
            (0.1, 0.5, f64::NAN),
        ] {
            assert_eq!(
                fenced_bank(bank, off, h, &perf, max_bank, lag, f64::INFINITY).to_bits(),
                f64::to_bits(bank)
            );
        }
        assert!(fenced_bank(f64::NAN, 0.5, 1.0, &perf, max_bank, lag, f64::INFINITY).is_nan());
    }

    #[test]
    fn heading_off_is_signed_right_of_the_required_heading_and_wrapped() {
        // What the guidance passes as `heading_off`: wrap_pi(heading − required).
        let off = |heading: f64, required: f64| crate::frames::wrap_pi(heading - required);
        assert!((off(deg_to_rad(100.0), deg_to_rad(90.0)) - deg_to_rad(10.0)).abs() < 1e-12);
        assert!((off(deg_to_rad(350.0), deg_to_rad(10.0)) + deg_to_rad(20.0)).abs() < 1e-12);
        assert!((rad_deg(LANDING_HEADING_LIMIT) - 80.0).abs() < 1e-12);
    }

    #[test]
    fn the_budget_in_turn_radii_is_the_larger_of_the_two() {
        let (p1, _, _) = p1();
        let p2 = crate::scenario::canopy::Preset::Parafoil2
            .canopy()
            .performance(1.225);
        // Off: the metres alone, whatever the canopy.
        for r in [p1.min_radius, p2.min_radius, 1.0, f64::NAN] {
            assert_eq!(miss_budget(r, false), LANDING_FENCE_MISS_BUDGET);
        }
        // On: three turn radii where that is more (at sea level Parafoil 1 about 61 m, Parafoil 2
        // about 360 m), the metres for a canopy that turns tighter, and for a radius that is no
        // number.
        let b1 = miss_budget(p1.min_radius, true);
        let b2 = miss_budget(p2.min_radius, true);
        assert_eq!(b1, LANDING_FENCE_BUDGET_RADII * p1.min_radius);
        println!("budgets at sea level: Parafoil 1 {b1:.1} m, Parafoil 2 {b2:.1} m");
        assert!(b1 > 50.0 && b1 < 70.0, "{b1}");
        assert!(b2 > 300.0 && b2 < 420.0, "{b2}");
        assert_eq!(miss_budget(5.0, true), LANDING_FENCE_MISS_BUDGET);
        for r in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -200.0] {
            assert_eq!(miss_budget(r, true), LANDING_FENCE_MISS_BUDGET, "{r}");
        }
        // A correction over the metres but within the radii is fenced with the larger budget
        // (Parafoil 2's bank limit and lag).
        let c2 = crate::scenario::canopy::Preset::Parafoil2.canopy();
        let max_bank = c2.performance_with_fraction(1.225, 1.0).max_bank;
        let (perf, lag) = (p2, c2.bank_time_constant);
        let off = deg_to_rad(120.0);
        let h = perf.sink_rate(0.0) * 0.8 * fence_window(&perf, lag);
        let small = fenced_bank(0.0, off, h, &perf, max_bank, lag, LANDING_FENCE_MISS_BUDGET);
        let large = fenced_bank(0.0, off, h, &perf, max_bank, lag, b2);
        assert_eq!(small.to_bits(), 0.0f64.to_bits());
        assert!(large < 0.0, "{large}");
    }

    fn rad_deg(r: f64) -> f64 {
        crate::frames::rad_to_deg(r)
    }
}
