//! Simple CSV wind tables whose header declares the units and the height datum.
//!
//! # Header grammar
//!
//! The first line that is neither blank nor a `#` comment is the header. The delimiter is `,`
//! (or `;`, or a tab, when the header has no comma; then a decimal comma `12,5` is accepted in
//! values). Each column name is lower-cased and split into words at `_`, space, `-`, `(`, `)`,
//! `[`, `]` (quotes around names are removed); `m s` joins to `ms` and `km h` to `kmh`. The words
//! are, in any order:
//!
//! | role | words |
//! |---|---|
//! | height | `altitude` `alt` `height` `hgt` `hght` `h` `z` `elevation` `elev` |
//! | direction (from, meteorological) | `direction` `dir` `drct` `wdir` `from` |
//! | speed | `speed` `spd` `wspd` `sknt` `sped` `ws` `velocity` |
//! | u (toward east) / v (toward north) | `u` / `v` |
//! | pressure / temperature / dew point (optional, used for density) | `pressure` `pres` / `temperature` `temp` / `dewpoint` `dwpt` `td` (`dew point`) |
//! | length unit | `ft` `feet` `foot` · `m` `meter(s)` `metre(s)` |
//! | datum | `agl` · `msl` `amsl` `asl` |
//! | speed unit | `kt` `kts` `knot(s)` · `ms` `m/s` `mps` · `kmh` `km/h` `kph` `kmph` · `mph` |
//! | angle unit (optional) | `deg` `degree(s)` `degt` |
//! | ignored | `wind` and any other word in a column that has a role |
//!
//! Rules: the height column needs one length unit and one datum (`altitude_ft_agl`,
//! `height (m MSL)`); speed, u and v need one speed unit (`speed_kt`, `u_ms`); directions are
//! degrees and always the *from* direction (a name with `to`/`toward` is refused). Exactly one
//! height column and either direction + speed or u + v (not both). u/v are toward components
//! (u east, v north): `u=+10, v=0` is a wind from 270°. A column with no role is ignored with a
//! warning; anything ambiguous (two roles, two units, two datums, a unit that does not fit the
//! role, a role given twice, a missing unit or datum) is an error naming the column.
//!
//! Heights are taken as geometric. Rows: empty cells are missing; a short row means the trailing
//! cells are missing; more cells than header columns is an error. Example:
//!
//! ```text
//! altitude_ft_agl,direction_deg,speed_kt
//! 0,270,10
//! 3000,280,25
//! ```

use glam::DVec2;

use crate::error::Result;
use crate::frames::wind_from;

use super::{
    check_size, clean, number, numbered_lines, parse_error, push_level, HeightDatum, RawLevel,
    Sounding, SoundingFormat, SoundingLevel, SpeedUnit, Station, Warning,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Height,
    Direction,
    Speed,
    U,
    V,
    Pressure,
    Temperature,
    Dewpoint,
}

impl Role {
    fn name(self) -> &'static str {
        match self {
            Role::Height => "height",
            Role::Direction => "direction",
            Role::Speed => "speed",
            Role::U => "u",
            Role::V => "v",
            Role::Pressure => "pressure",
            Role::Temperature => "temperature",
            Role::Dewpoint => "dew point",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Unit {
    Length(f64, &'static str),
    Speed(SpeedUnit),
    Angle,
}

#[derive(Debug, Clone, Copy)]
struct Column {
    role: Role,
    length_factor: f64,
    speed: SpeedUnit,
}

fn words(name: &str) -> Vec<String> {
    let lower = name.trim().trim_matches('"').to_lowercase();
    let raw: Vec<&str> = lower
        .split(['_', ' ', '-', '(', ')', '[', ']'])
        .filter(|w| !w.is_empty())
        .collect();
    let mut out = Vec::with_capacity(raw.len());
    let mut i = 0;
    while i < raw.len() {
        let joined = match (raw[i], raw.get(i + 1).copied()) {
            ("m", Some("s")) => Some("ms"),
            ("km", Some("h")) => Some("kmh"),
            ("dew", Some("point")) => Some("dewpoint"),
            _ => None,
        };
        match joined {
            Some(j) => {
                out.push(j.to_string());
                i += 2;
            }
            None => {
                out.push(raw[i].to_string());
                i += 1;
            }
        }
    }
    out
}

fn role_of(w: &str) -> Option<Role> {
    Some(match w {
        "altitude" | "alt" | "height" | "hgt" | "hght" | "h" | "z" | "elevation" | "elev" => {
            Role::Height
        }
        "direction" | "dir" | "drct" | "wdir" | "from" => Role::Direction,
        "speed" | "spd" | "wspd" | "sknt" | "sped" | "ws" | "velocity" => Role::Speed,
        "u" => Role::U,
        "v" => Role::V,
        "pressure" | "pres" => Role::Pressure,
        "temperature" | "temp" => Role::Temperature,
        "dewpoint" | "dwpt" | "td" => Role::Dewpoint,
        _ => return None,
    })
}

fn unit_of(w: &str) -> Option<Unit> {
    Some(match w {
        "ft" | "feet" | "foot" => Unit::Length(0.3048, "ft"),
        "m" | "meter" | "meters" | "metre" | "metres" => Unit::Length(1.0, "m"),
        "kt" | "kts" | "knot" | "knots" => Unit::Speed(SpeedUnit::Knots),
        "ms" | "m/s" | "mps" => Unit::Speed(SpeedUnit::MetresPerSecond),
        "kmh" | "km/h" | "kph" | "kmph" => Unit::Speed(SpeedUnit::KilometresPerHour),
        "mph" => Unit::Speed(SpeedUnit::MilesPerHour),
        "deg" | "degree" | "degrees" | "degt" => Unit::Angle,
        _ => return None,
    })
}

fn datum_of(w: &str) -> Option<HeightDatum> {
    match w {
        "agl" => Some(HeightDatum::Agl),
        "msl" | "amsl" | "asl" => Some(HeightDatum::Msl),
        _ => None,
    }
}

/// Parsed header: one optional column per index, the height datum, and what was understood.
struct Header {
    columns: Vec<Option<Column>>,
    datum: HeightDatum,
    height_text: String,
    speed_unit: SpeedUnit,
    speed_text: String,
    uv: bool,
}

fn parse_header(
    line_no: usize,
    header: &str,
    delim: char,
    warnings: &mut Vec<Warning>,
) -> Result<Header> {
    let mut columns = Vec::new();
    let mut datum = None;
    let mut seen: Vec<(Role, usize)> = Vec::new();
    let mut height_text = String::new();
    let mut speed_text = String::new();
    let mut speed_unit = None;
    let mut col_pos = 1;
    for (i, name) in header.split(delim).enumerate() {
        let here = col_pos;
        col_pos += name.chars().count() + 1;
        let label = super::truncate(name.trim(), 40);
        let err = |m: String| {
            parse_error(
                line_no,
                Some(here),
                format!("column {} `{label}`: {m}", i + 1),
            )
        };
        let ws = words(name);
        if ws
            .iter()
            .any(|w| matches!(w.as_str(), "to" | "toward" | "towards"))
        {
            return Err(err(
                "toward directions are not accepted; give the meteorological from-direction \
                 (e.g. from_deg) or u/v toward components (e.g. u_ms,v_ms)"
                    .into(),
            ));
        }
        let roles: Vec<Role> = ws.iter().filter_map(|w| role_of(w)).collect();
        let units: Vec<Unit> = ws.iter().filter_map(|w| unit_of(w)).collect();
        let datums: Vec<HeightDatum> = ws.iter().filter_map(|w| datum_of(w)).collect();
        let mut distinct = roles.clone();
        distinct.dedup();
        let role = match distinct.as_slice() {
            [] => {
                warnings.push(Warning {
                    line: line_no,
                    message: format!("column {} `{label}` not understood; ignored", i + 1),
                });
                columns.push(None);
                continue;
            }
            [r] => *r,
            many => {
                return Err(err(format!(
                    "ambiguous: names both {} and {}",
                    many[0].name(),
                    many[1].name()
                )))
            }
        };
        if let Some(&(_, other)) = seen.iter().find(|(r, _)| *r == role) {
            return Err(err(format!(
                "the {} is already given by column {}",
                role.name(),
                other + 1
            )));
        }
        seen.push((role, i));
        if units.len() > 1 {
            return Err(err("ambiguous: more than one unit".into()));
        }
        let mut column = Column {
            role,
            length_factor: 1.0,
            speed: SpeedUnit::MetresPerSecond,
        };
        match role {
            Role::Height => {
                let Some(Unit::Length(f, sym)) = units.first().copied() else {
                    return Err(err(
                        "a height needs a length unit (ft or m) and a datum (agl or msl), e.g. \
                         altitude_ft_agl or height_m_msl"
                            .into(),
                    ));
                };
                let d =
                    match datums.as_slice() {
                        [d] => *d,
                        [] => return Err(err(
                            "a height needs a datum: agl (above ground) or msl (above sea level), \
                             e.g. altitude_ft_agl"
                                .into(),
                        )),
                        _ => return Err(err("ambiguous: more than one datum".into())),
                    };
                column.length_factor = f;
                datum = Some(d);
                height_text = format!(
                    "{sym} {}",
                    if d == HeightDatum::Agl { "AGL" } else { "MSL" }
                );
            }
            Role::Speed | Role::U | Role::V => match units.first().copied() {
                Some(Unit::Speed(u)) => {
                    column.speed = u;
                    if let Some(prev) = speed_unit {
                        if prev != u {
                            return Err(err(format!(
                                "uses {} while another wind column uses {}",
                                u.symbol(),
                                SpeedUnit::symbol(prev)
                            )));
                        }
                    }
                    speed_unit = Some(u);
                    speed_text = if speed_text.is_empty() {
                        label.clone()
                    } else {
                        format!("{speed_text}, {label}")
                    };
                }
                _ => {
                    return Err(err(format!(
                        "a {} needs a speed unit: kt, m/s (ms), km/h (kmh) or mph, e.g. speed_kt",
                        role.name()
                    )))
                }
            },
            Role::Direction => {
                if matches!(units.first(), Some(Unit::Length(..)) | Some(Unit::Speed(_))) {
                    return Err(err(
                        "a direction is in degrees; the unit does not fit".into()
                    ));
                }
            }
            Role::Pressure | Role::Temperature | Role::Dewpoint => {
                if !units.is_empty() && !matches!(units.first(), Some(Unit::Angle)) {
                    return Err(err(format!("the unit does not fit a {}", role.name())));
                }
            }
        }
        if role != Role::Height && !datums.is_empty() {
            return Err(err(format!(
                "a datum (agl/msl) does not fit a {}",
                role.name()
            )));
        }
        columns.push(Some(column));
    }
    let has = |r: Role| seen.iter().any(|(x, _)| *x == r);
    let no_wind = || {
        parse_error(
            line_no,
            None,
            "the header needs a height column and either direction + speed or u + v columns, \
             e.g. altitude_ft_agl,direction_deg,speed_kt",
        )
    };
    let Some(datum) = datum else {
        return Err(no_wind());
    };
    let polar = has(Role::Direction) || has(Role::Speed);
    let uv = has(Role::U) || has(Role::V);
    if polar && uv {
        return Err(parse_error(
            line_no,
            None,
            "ambiguous header: both direction/speed and u/v columns; keep one pair",
        ));
    }
    let complete = (has(Role::Direction) && has(Role::Speed)) || (has(Role::U) && has(Role::V));
    if !complete {
        return Err(no_wind());
    }
    Ok(Header {
        columns,
        datum,
        height_text,
        speed_unit: speed_unit.unwrap_or(SpeedUnit::MetresPerSecond),
        speed_text,
        uv,
    })
}

/// Parses a simple CSV wind table (grammar in the module docs).
pub fn parse(text: &str) -> Result<Sounding> {
    check_size(text)?;
    let lines = numbered_lines(text);
    let content = |l: &str| {
        let t = l.trim();
        !t.is_empty() && !t.starts_with('#')
    };
    let Some(hi) = lines.iter().position(|(_, l)| content(l)) else {
        return Err(parse_error(1, None, "empty input: no CSV header"));
    };
    let (header_no, header_text) = lines[hi];
    let header_text = header_text.trim_start_matches('\u{feff}');
    let delim = if header_text.contains(',') {
        ','
    } else if header_text.contains(';') {
        ';'
    } else {
        '\t'
    };
    let mut warnings = Vec::new();
    let header = parse_header(header_no, header_text, delim, &mut warnings)?;
    let mut raw: Vec<RawLevel> = Vec::new();
    for &(line_no, line) in &lines[hi + 1..] {
        if !content(line) {
            continue;
        }
        let mut level = SoundingLevel::default();
        let (mut u, mut v) = (None, None);
        let mut col = 1;
        for (i, field) in line.split(delim).enumerate() {
            let here = col;
            col += field.chars().count() + 1;
            let Some(slot) = header.columns.get(i) else {
                return Err(parse_error(
                    line_no,
                    Some(here),
                    format!(
                        "more cells than the {} header columns",
                        header.columns.len()
                    ),
                ));
            };
            let Some(c) = slot else { continue };
            let cleaned;
            let mut f = field.trim().trim_matches('"');
            if delim != ',' && f.contains(',') {
                cleaned = f.replace(',', ".");
                f = &cleaned;
            }
            let x = number(f, line_no, here, c.role.name())?;
            match c.role {
                Role::Height => {
                    let h = x.map(|h| h * c.length_factor);
                    match header.datum {
                        HeightDatum::Agl => level.height_agl_m = h,
                        HeightDatum::Msl => level.height_msl_m = h,
                    }
                }
                Role::Direction => level.wind_from_deg = x,
                Role::Speed => level.wind_speed_ms = x.map(|s| c.speed.to_ms(s)),
                Role::U => u = x.map(|s| c.speed.to_ms(s)),
                Role::V => v = x.map(|s| c.speed.to_ms(s)),
                Role::Pressure => level.pressure_hpa = x,
                Role::Temperature => level.temperature_c = x,
                Role::Dewpoint => level.dewpoint_c = x,
            }
        }
        if header.uv {
            if let (Some(u), Some(v)) = (u, v) {
                // Toward components: north = v, east = u.
                let (from, speed) = wind_from(DVec2::new(v, u));
                level.wind_from_deg = Some(from);
                level.wind_speed_ms = Some(speed);
            }
        }
        push_level(&mut raw, line_no, level)?;
    }
    if raw.is_empty() {
        return Err(parse_error(
            header_no,
            None,
            "the CSV has a header but no data rows",
        ));
    }
    warnings.insert(
        0,
        Warning {
            line: header_no,
            message: format!(
                "read heights as {}, winds as {} in {}{}",
                header.height_text,
                if header.uv {
                    "u/v toward components"
                } else {
                    "from-direction + speed"
                },
                header.speed_unit.symbol(),
                if header.speed_text.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", header.speed_text)
                }
            ),
        },
    );
    let levels = clean(raw, header.datum, None, header_no, &mut warnings)?;
    Ok(Sounding {
        format: SoundingFormat::SimpleCsv,
        station: Station::default(),
        time: None,
        time_raw: None,
        title: None,
        wind_units: header.speed_unit,
        wind_units_header: header.speed_text,
        height_datum: header.datum,
        levels,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err_of(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn header_grammar() {
        let s = parse("altitude_ft_agl,direction_deg,speed_kt\n0,270,10\n1000,280,20\n").unwrap();
        assert_eq!(s.height_datum, HeightDatum::Agl);
        assert_eq!(s.wind_units, SpeedUnit::Knots);
        assert!((s.levels[1].height_agl_m.unwrap() - 304.8).abs() < 1e-9);
        assert!((s.levels[1].wind_speed_ms.unwrap() - 20.0 * 1852.0 / 3600.0).abs() < 1e-9);
        let s = parse("Height (m MSL); U m/s; V m/s\n100;0;-5,5\n").unwrap();
        assert_eq!(s.height_datum, HeightDatum::Msl);
        let (from, speed) = s.levels[0].wind().unwrap();
        assert!(
            from.abs() < 1e-9 && (speed - 5.5).abs() < 1e-12,
            "{from} {speed}"
        );
        let s = parse("z_m_agl,wdir,wspd_km/h\n0,90,36\n").unwrap();
        assert!((s.levels[0].wind_speed_ms.unwrap() - 10.0).abs() < 1e-12);
    }

    #[test]
    fn ambiguous_headers_name_the_column() {
        assert!(err_of("altitude,direction,speed_kt\n").contains("column 1 `altitude`"));
        assert!(err_of("altitude_ft,direction,speed_kt\n").contains("datum"));
        assert!(err_of("altitude_ft_agl,direction,speed\n").contains("column 3 `speed`"));
        assert!(err_of("altitude_ft_agl_msl,dir,speed_kt\n").contains("more than one datum"));
        assert!(err_of("alt_ft_agl,dir,speed_kt_ms\n").contains("more than one unit"));
        assert!(err_of("alt_ft_agl,toward_deg,speed_kt\n").contains("column 2"));
        assert!(err_of("alt_ft_agl,dir,speed_kt,u_kt,v_kt\n").contains("ambiguous header"));
        assert!(
            err_of("alt_ft_agl,dir,speed_kt,height_m_msl\n").contains("already given by column 1")
        );
        assert!(err_of("h_m_agl,dir_speed_kt\n").contains("ambiguous"));
    }

    #[test]
    fn row_errors_name_line_and_column() {
        match parse("h_m_agl,from_deg,speed_ms\n0,270,10\n5,27x,3\n").unwrap_err() {
            crate::Error::Parse { line, column, .. } => {
                assert_eq!(line, 3);
                assert_eq!(column, Some(3));
            }
            e => panic!("{e}"),
        }
    }
}
