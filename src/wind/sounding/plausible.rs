//! Physical ranges every parsed value must fall in. Archives write placeholders (a latitude of
//! −99.99, an IGRA coordinate of 999.9999, a height of 6,000,000 m from a corrupted row) that
//! are numbers but not measurements; they are treated as missing, each with a warning, so that
//! no placeholder reaches the wind profile or the ground elevation.

use super::{line_list, HeightDatum, RawLevel, SoundingLevel, Station, Warning};

/// Heights a sounding level may have, m (MSL or AGL): below the Dead Sea shore to far above the
/// highest balloon bursts (about 50 km).
pub const HEIGHT_M: (f64, f64) = (-1_000.0, 100_000.0);
/// Pressure, hPa (extrapolated below-ground levels reach about 1,100 hPa).
pub const PRESSURE_HPA: (f64, f64) = (0.0, 1_200.0);
/// Temperature and dew point, °C.
pub const TEMPERATURE_C: (f64, f64) = (-150.0, 70.0);
/// Relative humidity, % (reports slightly above 100 % occur).
pub const HUMIDITY_PCT: (f64, f64) = (0.0, 110.0);
/// Mixing ratio, g/kg.
pub const MIXING_RATIO_G_KG: (f64, f64) = (0.0, 100.0);
/// Station (ground) elevation, m MSL: the range of `ground_elevation_m`.
pub const ELEVATION_M: (f64, f64) = (-500.0, 9_000.0);

fn inside(x: f64, (lo, hi): (f64, f64)) -> bool {
    x.is_finite() && (lo..=hi).contains(&x)
}

/// Drops station coordinates and elevation outside the Earth's ranges, with a warning each.
pub(crate) fn check_station(station: &mut Station, line: usize, warnings: &mut Vec<Warning>) {
    let mut check = |value: &mut Option<f64>, range: (f64, f64), what: &str| {
        if let Some(v) = *value {
            if !inside(v, range) {
                warnings.push(Warning {
                    line,
                    message: format!(
                        "station {what} {v} is outside {} to {} (a placeholder); treated as \
                         missing",
                        range.0, range.1
                    ),
                });
                *value = None;
            }
        }
    };
    check(&mut station.latitude_deg, (-90.0, 90.0), "latitude");
    check(&mut station.longitude_deg, (-180.0, 360.0), "longitude");
    check(&mut station.elevation_m, ELEVATION_M, "elevation (m MSL)");
}

/// Clears every value of the raw levels that lies outside its physical range; a row whose
/// height is implausible loses its height (and is then skipped by the cleaning). One warning per
/// quantity lists the lines.
pub(crate) fn check_levels(raw: &mut [RawLevel], datum: HeightDatum, warnings: &mut Vec<Warning>) {
    type Field = fn(&mut SoundingLevel) -> &mut Option<f64>;
    fn msl(l: &mut SoundingLevel) -> &mut Option<f64> {
        &mut l.height_msl_m
    }
    fn agl(l: &mut SoundingLevel) -> &mut Option<f64> {
        &mut l.height_agl_m
    }
    fn pressure(l: &mut SoundingLevel) -> &mut Option<f64> {
        &mut l.pressure_hpa
    }
    fn temperature(l: &mut SoundingLevel) -> &mut Option<f64> {
        &mut l.temperature_c
    }
    fn dewpoint(l: &mut SoundingLevel) -> &mut Option<f64> {
        &mut l.dewpoint_c
    }
    fn humidity(l: &mut SoundingLevel) -> &mut Option<f64> {
        &mut l.relative_humidity
    }
    fn mixing(l: &mut SoundingLevel) -> &mut Option<f64> {
        &mut l.mixing_ratio_g_kg
    }
    let height: Field = match datum {
        HeightDatum::Msl => msl,
        HeightDatum::Agl => agl,
    };
    let fields: [(&str, Field, (f64, f64), &str); 6] = [
        ("height", height, HEIGHT_M, "m"),
        ("pressure", pressure, PRESSURE_HPA, "hPa"),
        ("temperature", temperature, TEMPERATURE_C, "°C"),
        ("dew point", dewpoint, TEMPERATURE_C, "°C"),
        ("relative humidity", humidity, HUMIDITY_PCT, "%"),
        ("mixing ratio", mixing, MIXING_RATIO_G_KG, "g/kg"),
    ];
    for (what, field, range, unit) in fields {
        let mut lines = Vec::new();
        let mut example = 0.0;
        for r in raw.iter_mut() {
            let slot = field(&mut r.level);
            if let Some(v) = *slot {
                if !inside(v, range) || (what == "pressure" && v == 0.0) {
                    if lines.is_empty() {
                        example = v;
                    }
                    lines.push(r.line);
                    *slot = None;
                }
            }
        }
        if !lines.is_empty() {
            warnings.push(Warning {
                line: lines[0],
                message: format!(
                    "{what} outside {} to {} {unit} (e.g. {example}) on {} row(s) (line {}); \
                     {}",
                    range.0,
                    range.1,
                    lines.len(),
                    line_list(&lines),
                    if what == "height" {
                        "those rows are skipped"
                    } else {
                        "treated as missing"
                    }
                ),
            });
        }
    }
}
