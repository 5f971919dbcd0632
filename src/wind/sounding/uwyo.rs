//! University of Wyoming TEXT:LIST: the HTML page as served (upper-case tags), browser-saved
//! (lower-case tags, `<pre>` on the rule line), or bare text (title line + table, or the table
//! only); one or several soundings per page.
//!
//! The table is fixed width: 7-character right-aligned cells, columns named by the header line
//! (`PRES HGHT TEMP DWPT RELH MIXR DRCT SKNT|SPED THTA THTE THTV`). Blank cells are missing
//! values; a short row (trailing blanks stripped) means the remaining cells are missing. Rows are
//! never split on whitespace. The speed unit comes from the header (`SKNT` knots, `SPED` m/s) and
//! must agree with the units line. `HGHT` is geopotential and converted to geometric height.
//! The station block (`Station identifier:` … `Station elevation:`) after each table overrides
//! what the `<H2>` title says; `******` and `-9999.0` mean missing.

use crate::error::Result;
use crate::model::atmosphere::geometric_from_geopotential;

use super::{
    clean, format_time, non_ascii_column, number, numbered_lines, parse_error, pick_error,
    push_level, HeightDatum, RawLevel, Sounding, SoundingFormat, SoundingLevel, SpeedUnit, Station,
    Warning,
};

const CELL: usize = 7;

/// Removes `<…>` tags (an unterminated `<` drops the rest of the line).
pub(crate) fn strip_tags(line: &str) -> String {
    let mut out = String::with_capacity(line.len());
    let mut in_tag = false;
    for c in line.chars() {
        match (in_tag, c) {
            (false, '<') => in_tag = true,
            (true, '>') => in_tag = false,
            (false, _) => out.push(c),
            _ => {}
        }
    }
    out
}

/// Decodes the few HTML entities that appear in titles; anything else is left as written.
pub(crate) fn decode_entities(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&#39;", "'")
        .replace("&apos;", "'")
        .replace("&nbsp;", " ")
        .replace("&amp;", "&")
}

/// Is this (tag-stripped) line the column header of a TEXT:LIST table?
pub(crate) fn is_column_header(line: &str) -> bool {
    let mut pres = false;
    let mut hght = false;
    let mut wind = false;
    for t in line.split_whitespace() {
        match t {
            "PRES" => pres = true,
            "HGHT" => hght = true,
            "SKNT" | "SPED" | "DRCT" => wind = true,
            _ => {}
        }
    }
    pres && hght && wind
}

/// Removes leading tags such as `<pre>` from a table line, returning the rest.
fn strip_leading_tags(line: &str) -> &str {
    let mut rest = line;
    while let Some(r) = rest.strip_prefix('<') {
        match r.find('>') {
            Some(p) => rest = &r[p + 1..],
            None => return "",
        }
    }
    rest
}

/// Column layout read from the header line.
struct Columns {
    pres: Option<usize>,
    hght: usize,
    temp: Option<usize>,
    dwpt: Option<usize>,
    relh: Option<usize>,
    mixr: Option<usize>,
    drct: usize,
    speed: usize,
    unit: SpeedUnit,
    unit_text: String,
    width: usize,
}

/// One table found in the page (lines are 0-based indices into the numbered lines).
struct Block {
    header: usize,
    table_end: usize,
}

fn is_rule(s: &str) -> bool {
    let t = s.trim();
    t.len() >= 10 && t.bytes().all(|b| b == b'-')
}

fn is_data_row(s: &str) -> bool {
    let t = s.trim_start();
    !is_rule(s)
        && t.bytes()
            .next()
            .is_some_and(|b| b.is_ascii_digit() || b == b'-' || b == b'+' || b == b'.')
}

fn find_blocks(lines: &[(usize, &str)]) -> Vec<Block> {
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if is_column_header(&strip_tags(lines[i].1)) {
            let header = i;
            let mut j = i + 1;
            // Units line and rules.
            while j < lines.len() {
                let s = strip_leading_tags(lines[j].1);
                if is_rule(s) || (!is_data_row(s) && s.contains("hPa")) {
                    j += 1;
                } else {
                    break;
                }
            }
            while j < lines.len() {
                let s = strip_leading_tags(lines[j].1);
                if !is_data_row(s) {
                    break;
                }
                j += 1;
                if s.contains('<') {
                    break;
                }
            }
            blocks.push(Block {
                header,
                table_end: j,
            });
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    blocks
}

fn read_columns(lines: &[(usize, &str)], block: &Block) -> Result<Columns> {
    let (line_no, raw) = lines[block.header];
    let header = strip_leading_tags(raw);
    let header = header.split('<').next().unwrap_or("");
    if let Some(c) = non_ascii_column(header) {
        return Err(parse_error(
            line_no,
            Some(c),
            "non-ASCII character in the column header",
        ));
    }
    let mut names: Vec<&str> = Vec::new();
    let mut start = 0;
    while start < header.len() {
        let end = (start + CELL).min(header.len());
        let cell = header.get(start..end).unwrap_or("");
        let t = cell.trim();
        if t.contains(char::is_whitespace) {
            return Err(parse_error(
                line_no,
                Some(start + 1),
                "the column header is not in 7-character columns",
            ));
        }
        names.push(t);
        start = end;
    }
    while names.last() == Some(&"") {
        names.pop();
    }
    let find = |n: &str| names.iter().position(|&x| x == n);
    let missing = |n: &str| {
        parse_error(
            line_no,
            None,
            format!("the column header has no {n} column (or it is not in 7-character columns)"),
        )
    };
    let hght = find("HGHT").ok_or_else(|| missing("HGHT"))?;
    let drct = find("DRCT").ok_or_else(|| missing("DRCT"))?;
    let (speed, header_unit) = match (find("SKNT"), find("SPED")) {
        (Some(i), None) => (i, SpeedUnit::Knots),
        (None, Some(i)) => (i, SpeedUnit::MetresPerSecond),
        (Some(_), Some(_)) => {
            return Err(parse_error(
                line_no,
                None,
                "the header has both SKNT and SPED speed columns; cannot tell which to use",
            ))
        }
        (None, None) => return Err(missing("SKNT (knots) or SPED (m/s)")),
    };
    // The units line, when present, must agree with the header.
    let mut unit_text = names[speed].to_string();
    if let Some(&(unit_line, u)) = lines.get(block.header + 1) {
        let u = strip_tags(u);
        let tokens: Vec<&str> = u.split_whitespace().collect();
        if tokens.contains(&"hPa") {
            let token = if tokens.len() == names.len() {
                tokens.get(speed).copied()
            } else {
                tokens
                    .iter()
                    .copied()
                    .find(|t| matches!(*t, "knot" | "knots" | "kt" | "m/s"))
            };
            if let Some(t) = token {
                let unit = match t {
                    "knot" | "knots" | "kt" => Some(SpeedUnit::Knots),
                    "m/s" => Some(SpeedUnit::MetresPerSecond),
                    _ => None,
                };
                match unit {
                    Some(x) if x != header_unit => {
                        return Err(parse_error(
                            unit_line,
                            None,
                            format!(
                                "speed column {} says {} but the units line says `{t}`",
                                names[speed],
                                header_unit.symbol()
                            ),
                        ))
                    }
                    Some(_) => unit_text = format!("{} {t}", names[speed]),
                    None => {}
                }
            }
        }
    }
    Ok(Columns {
        pres: find("PRES"),
        hght,
        temp: find("TEMP"),
        dwpt: find("DWPT"),
        relh: find("RELH"),
        mixr: find("MIXR"),
        drct,
        speed,
        unit: header_unit,
        unit_text,
        width: names.len() * CELL,
    })
}

fn parse_row(
    line_no: usize,
    raw: &str,
    cols: &Columns,
    warnings: &mut Vec<Warning>,
) -> Result<SoundingLevel> {
    let row = strip_leading_tags(raw);
    let offset = raw.len() - row.len();
    let row = row.split('<').next().unwrap_or("");
    if let Some(c) = non_ascii_column(row) {
        return Err(parse_error(
            line_no,
            Some(c + offset),
            "non-ASCII character in a table row",
        ));
    }
    if let Some(p) = row.find('\t') {
        return Err(parse_error(
            line_no,
            Some(p + 1 + offset),
            "tab character in a fixed-width row (the table must keep its spaces; re-copy it \
             from the page or the saved file)",
        ));
    }
    let trimmed = row.trim_end();
    if trimmed.len() > cols.width {
        return Err(parse_error(
            line_no,
            Some(cols.width + 1 + offset),
            format!(
                "row is longer than the {} columns of the header",
                cols.width / CELL
            ),
        ));
    }
    // Cells are right-aligned, so a row whose text ends inside a cell was cut there (a
    // truncated copy): `     45` cut to `     4` would read 4. That cell is missing instead.
    let cut = (!trimmed.len().is_multiple_of(CELL)).then_some(trimmed.len() / CELL);
    if let Some(c) = cut {
        warnings.push(Warning {
            line: line_no,
            message: format!(
                "row ends inside column {} (at character {}): the row was cut; that cell is \
                 treated as missing",
                c + 1,
                trimmed.len() + offset
            ),
        });
    }
    let get = |i: Option<usize>, what: &str| -> Result<Option<f64>> {
        let Some(i) = i else { return Ok(None) };
        if cut == Some(i) {
            return Ok(None);
        }
        let a = (i * CELL).min(trimmed.len());
        let b = ((i + 1) * CELL).min(trimmed.len());
        let cell = trimmed.get(a..b).unwrap_or("");
        number(cell, line_no, a + 1 + offset, what)
    };
    let height = get(Some(cols.hght), "HGHT")?;
    let speed = get(Some(cols.speed), "wind speed")?;
    Ok(SoundingLevel {
        pressure_hpa: get(cols.pres, "PRES")?,
        height_msl_m: height.map(geometric_from_geopotential),
        height_agl_m: None,
        temperature_c: get(cols.temp, "TEMP")?,
        dewpoint_c: get(cols.dwpt, "DWPT")?,
        mixing_ratio_g_kg: get(cols.mixr, "MIXR")?,
        relative_humidity: get(cols.relh, "RELH")?,
        wind_from_deg: get(Some(cols.drct), "DRCT")?,
        wind_speed_mps: speed.map(|v| cols.unit.to_mps(v)),
        line: line_no,
    })
}

const MONTHS: [&str; 12] = [
    "jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec",
];

/// `12Z 11 Feb 2021` → `2021-02-11 12:00Z`.
fn title_time(s: &str) -> Option<String> {
    let t: Vec<&str> = s.split_whitespace().collect();
    let hh: u32 = t.first()?.strip_suffix(['Z', 'z'])?.parse().ok()?;
    let d: u32 = t.get(1)?.parse().ok()?;
    let m = t.get(2)?.to_ascii_lowercase();
    let mo = MONTHS.iter().position(|x| m.starts_with(x))? as u32 + 1;
    let y: i32 = t.get(3)?.parse().ok()?;
    format_time(y, mo, d, hh, 0)
}

/// `210211/1200` → `2021-02-11 12:00Z` (two-digit years ≥ 70 are 19xx).
pub(crate) fn block_time(s: &str) -> Option<String> {
    let (date, hm) = s.split_once('/')?;
    if date.len() != 6
        || hm.len() != 4
        || !date.bytes().chain(hm.bytes()).all(|b| b.is_ascii_digit())
    {
        return None;
    }
    let n = |s: &str| s.parse::<u32>().ok();
    let yy = n(&date[0..2])?;
    let y = if yy >= 70 { 1900 + yy } else { 2000 + yy } as i32;
    format_time(
        y,
        n(&date[2..4])?,
        n(&date[4..6])?,
        n(&hm[0..2])?,
        n(&hm[2..4])?,
    )
}

fn parse_title(title: &str, station: &mut Station) -> Option<(String, String)> {
    let lower = title.to_ascii_lowercase();
    let p = lower.find(" observations at ")?;
    let left = title.get(..p)?;
    let right = title.get(p + " observations at ".len()..)?.trim();
    let mut tokens = left.split_whitespace().peekable();
    if let Some(n) = tokens.peek().and_then(|t| t.parse::<u32>().ok()) {
        station.number = Some(n);
        tokens.next();
    }
    if let Some(id) = tokens.peek() {
        if (3..=4).contains(&id.len())
            && id
                .bytes()
                .all(|b| b.is_ascii_uppercase() || b.is_ascii_digit())
            && id.bytes().any(|b| b.is_ascii_uppercase())
        {
            station.identifier = Some(id.to_string());
            tokens.next();
        }
    }
    let name: Vec<&str> = tokens.collect();
    if !name.is_empty() {
        station.name = Some(name.join(" "));
    }
    title_time(right).map(|t| (t, right.to_string()))
}

fn metadata_number(v: &str) -> Option<f64> {
    let t = v.trim();
    if t.is_empty() || t.starts_with('*') {
        return None;
    }
    let x: f64 = t.parse().ok()?;
    (x.is_finite() && x > -9000.0).then_some(x)
}

/// Where sounding `index` lies in the page: its title line (if any) and the end (exclusive) of
/// the station-information lines after its table.
fn extent(lines: &[(usize, &str)], blocks: &[Block], index: usize) -> (Option<usize>, usize) {
    let block = &blocks[index];
    let region_start = if index == 0 {
        0
    } else {
        blocks[index - 1].table_end
    };
    let region_end = blocks.get(index + 1).map_or(lines.len(), |b| b.header);
    let is_title = |s: &str| s.to_ascii_lowercase().contains(" observations at ");
    // Title: the last "… Observations at …" line before the header, else (first block only) the
    // last text line before it.
    let title_idx = (region_start..block.header)
        .rev()
        .find(|&i| is_title(&strip_tags(lines[i].1)))
        .or_else(|| {
            (region_start..block.header).rev().find(|&i| {
                let s = strip_tags(lines[i].1);
                index == 0 && !s.trim().is_empty() && !is_rule(&s)
            })
        });
    let next_title = blocks.get(index + 1).and_then(|next| {
        (block.table_end..next.header)
            .rev()
            .find(|&i| is_title(&strip_tags(lines[i].1)))
    });
    (title_idx, next_title.unwrap_or(region_end))
}

/// The 1-based line numbers of sounding `pick` of a page of several (the page's lines before its
/// first sounding, then the picked one's title, table and station information), or `None` for a
/// page of one sounding or a `pick` beyond the last ([`super::single`]).
pub(super) fn lines_of_sounding(text: &str, pick: usize) -> Result<Option<Vec<usize>>> {
    let (lines, blocks, _) = page(text)?;
    if blocks.len() < 2 || pick >= blocks.len() {
        return Ok(None);
    }
    let first = extent(&lines, &blocks, 0).0.unwrap_or(blocks[0].header);
    let (title, end) = extent(&lines, &blocks, pick);
    let start = title.unwrap_or(blocks[pick].header);
    Ok(Some(
        lines[..first]
            .iter()
            .chain(&lines[start.max(first)..end])
            .map(|l| l.0)
            .collect(),
    ))
}

/// Parses sounding `index` of the page's blocks.
fn parse_block(
    lines: &[(usize, &str)],
    blocks: &[Block],
    index: usize,
    format: SoundingFormat,
) -> Result<Sounding> {
    let block = &blocks[index];
    let (title_idx, station_end) = extent(lines, blocks, index);

    let mut warnings = Vec::new();
    let mut station = Station::default();
    let mut title = None;
    let mut time = None;
    let mut time_raw = None;
    if let Some(i) = title_idx {
        let t = decode_entities(strip_tags(lines[i].1).trim());
        if let Some((norm, raw)) = parse_title(&t, &mut station) {
            time = Some(norm);
            time_raw = Some(raw);
        }
        title = Some(t);
    }
    for &(line_no, raw) in &lines[block.table_end.min(station_end)..station_end] {
        let s = strip_tags(raw);
        let Some((key, value)) = s.split_once(':') else {
            continue;
        };
        let value = value.trim();
        match key.trim() {
            k if k.ends_with("Station identifier") && !value.is_empty() => {
                station.identifier = Some(super::truncate(value, 16));
            }
            k if k.ends_with("Station number") => match value.parse::<u32>() {
                Ok(n) => station.number = Some(n),
                Err(_) => warnings.push(Warning {
                    line: line_no,
                    message: format!(
                        "station number `{}` not understood",
                        super::truncate(value, 20)
                    ),
                }),
            },
            k if k.ends_with("Observation time") => match block_time(value) {
                Some(t) => {
                    time = Some(t);
                    time_raw = Some(value.to_string());
                }
                None => warnings.push(Warning {
                    line: line_no,
                    message: format!(
                        "observation time `{}` not understood (expected YYMMDD/HHMM)",
                        super::truncate(value, 20)
                    ),
                }),
            },
            k if k.ends_with("Station latitude") => station.latitude_deg = metadata_number(value),
            k if k.ends_with("Station longitude") => station.longitude_deg = metadata_number(value),
            k if k.ends_with("Station elevation") => station.elevation_m = metadata_number(value),
            _ => {}
        }
    }

    super::plausible::check_station(&mut station, lines[block.header].0, &mut warnings);
    let cols = read_columns(lines, block)?;
    let mut raw: Vec<RawLevel> = Vec::new();
    for &(line_no, row) in &lines[block.header + 1..block.table_end] {
        let s = strip_leading_tags(row);
        if !is_data_row(s) {
            continue;
        }
        let level = parse_row(line_no, row, &cols, &mut warnings)?;
        push_level(&mut raw, line_no, level)?;
    }
    let header_line = lines[block.header].0;
    if raw.is_empty() {
        return Err(parse_error(header_line, None, "the table has no data rows"));
    }
    let levels = clean(
        raw,
        HeightDatum::Msl,
        station.elevation_m,
        header_line,
        &mut warnings,
    )?;
    Ok(Sounding {
        format,
        station,
        time,
        time_raw,
        title,
        wind_units: cols.unit,
        wind_units_header: cols.unit_text,
        height_datum: HeightDatum::Msl,
        levels,
        warnings,
    })
}

/// Numbered lines, the tables found in them, and the page flavour.
type Page<'a> = (Vec<(usize, &'a str)>, Vec<Block>, SoundingFormat);

fn page(text: &str) -> Result<Page<'_>> {
    let lines = numbered_lines(text);
    let blocks = find_blocks(&lines);
    if blocks.is_empty() {
        return Err(parse_error(
            1,
            None,
            "no TEXT:LIST table header (`PRES   HGHT … DRCT   SKNT`) found",
        ));
    }
    let head: String = text
        .chars()
        .take(4096)
        .collect::<String>()
        .to_ascii_lowercase();
    let format = if head.contains("<pre") || head.contains("<html") {
        SoundingFormat::UwyoListHtml
    } else {
        SoundingFormat::UwyoListText
    };
    Ok((lines, blocks, format))
}

/// Parses sounding `pick` (0-based, default the first) of a TEXT:LIST page or text.
pub fn parse_sounding(text: &str, pick: Option<usize>) -> Result<Sounding> {
    let text = super::prepare(text)?;
    let (lines, blocks, format) = page(&text)?;
    let index = pick.unwrap_or(0);
    if index >= blocks.len() {
        return Err(pick_error(index, blocks.len()));
    }
    parse_block(&lines, &blocks, index, format)
}

/// Parses every sounding of a TEXT:LIST page.
pub fn parse_all(text: &str) -> Result<Vec<Sounding>> {
    let text = super::prepare(text)?;
    let (lines, blocks, format) = page(&text)?;
    (0..blocks.len())
        .map(|i| parse_block(&lines, &blocks, i, format))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &str = "\
-----------------------------------------------------------------------------
   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SPED   THTA   THTE   THTV
    hPa      m      C      C      %   g/kg    deg    m/s      K      K      K
-----------------------------------------------------------------------------
 1000.0    100   10.0    5.0     70   5.00    270   10.0
  900.0   1000    5.0
  800.0   2000                                 90    5.5
";

    #[test]
    fn new_service_speed_is_metres_per_second() {
        let s = parse_sounding(TABLE, None).unwrap();
        assert_eq!(s.wind_units, SpeedUnit::MetresPerSecond);
        assert_eq!(s.format, SoundingFormat::UwyoListText);
        assert_eq!(s.levels.len(), 3);
        assert_eq!(s.levels[0].wind(), Some((270.0, 10.0)));
        // Short row: the remaining cells are missing, nothing is shifted.
        assert_eq!(s.levels[1].temperature_c, Some(5.0));
        assert_eq!(s.levels[1].wind(), None);
        assert_eq!(s.levels[2].wind(), Some((90.0, 5.5)));
    }

    #[test]
    fn units_line_must_agree() {
        let bad = TABLE.replace("    m/s", "   knot");
        let e = parse_sounding(&bad, None).unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
    }

    #[test]
    fn titles_and_times() {
        let mut st = Station::default();
        let (t, raw) =
            parse_title("72786 OTX Spokane Observations at 12Z 11 Feb 2021", &mut st).unwrap();
        assert_eq!(t, "2021-02-11 12:00Z");
        assert_eq!(raw, "12Z 11 Feb 2021");
        assert_eq!(st.number, Some(72786));
        assert_eq!(st.identifier.as_deref(), Some("OTX"));
        assert_eq!(st.name.as_deref(), Some("Spokane"));
        assert_eq!(
            block_time("991231/0000").as_deref(),
            Some("1999-12-31 00:00Z")
        );
        assert_eq!(block_time("99123/0000"), None);
        assert_eq!(decode_entities("A &amp; B &lt;x&gt;"), "A & B <x>");
    }

    #[test]
    fn tags_anywhere_on_table_lines_and_missing_metadata() {
        let page = "<h2>99999 Camp &amp; Field Observations at 00Z 02 Jan 2024</h2>\n\
<pre>   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV\n\
-----------------------------------------------------------------------------\n\
\x20 900.0   1000    5.0                          10     10\n\
\x20 800.0   2000    1.0                          20     20</pre><h3>Station</h3><pre>\n\
                           Station number: 99999\n\
                           Observation time: 240102/0000\n\
                           Station latitude: ******\n\
                          Station elevation: -9999.0\n</pre>";
        let s = parse_sounding(page, None).unwrap();
        assert_eq!(s.format, SoundingFormat::UwyoListHtml);
        assert_eq!(
            s.title.as_deref(),
            Some("99999 Camp & Field Observations at 00Z 02 Jan 2024")
        );
        assert_eq!(s.station.name.as_deref(), Some("Camp & Field"));
        assert_eq!(s.station.identifier, None);
        assert_eq!(
            (s.station.latitude_deg, s.station.elevation_m),
            (None, None)
        );
        assert_eq!(s.time.as_deref(), Some("2024-01-02 00:00Z"));
        assert_eq!(s.levels.len(), 2);
        assert_eq!(s.levels[1].wind(), Some((20.0, 20.0 * 1852.0 / 3600.0)));
    }

    #[test]
    fn tabs_are_refused_not_misread() {
        let bad = TABLE.replace("  900.0   1000", "  900.0\t1000");
        let e = parse_sounding(&bad, None).unwrap_err();
        assert!(e.to_string().contains("line 6, column 8"), "{e}");
    }

    #[test]
    fn bad_cell_names_line_and_column() {
        let bad = TABLE.replace("  900.0   1000    5.0", "  900.0   1x00    5.0");
        match parse_sounding(&bad, None).unwrap_err() {
            crate::Error::Parse { line, column, .. } => {
                assert_eq!(line, 6);
                assert_eq!(column, Some(11));
            }
            e => panic!("{e}"),
        }
    }
}
