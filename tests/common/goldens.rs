//! The goldens fixture, `tests/data/goldens.json`: the golden flight and campaign scenarios and
//! the bits they must produce. Compiled into the tests (`include_str!`), so the wasm tests read
//! the same file as the native ones. Update it with `scripts/update-goldens.sh` only.

#![allow(dead_code)]

const GOLDENS: &str = include_str!("../data/goldens.json");

fn entry(key: &str) -> serde_json::Value {
    let all: serde_json::Value = serde_json::from_str(GOLDENS).expect("tests/data/goldens.json");
    all[key].clone()
}

/// The golden flight's scenario document.
pub fn flight_scenario() -> String {
    entry("flight")["scenario"].to_string()
}

/// The golden flight's hash (`FlightOutput::hash`).
pub fn flight_hash() -> String {
    entry("flight")["hash"]
        .as_str()
        .expect("flight.hash")
        .to_string()
}

/// The golden campaign's scenario document (with its `campaign` block).
pub fn campaign_scenario() -> String {
    entry("campaign")["scenario"].to_string()
}

/// FNV-1a over the little-endian bytes of the golden campaign's landings (north, east per run).
pub fn campaign_digest() -> u64 {
    let text = entry("campaign")["landing_digest"]
        .as_str()
        .expect("campaign.landing_digest")
        .to_string();
    u64::from_str_radix(text.trim_start_matches("0x"), 16).expect("a hexadecimal digest")
}
