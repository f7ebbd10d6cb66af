//! Acceleration units as the agencies write them: `g`, `UNITS OF G`, `gal`, `cm/sec/sec`,
//! `CM/S**2`, `cm/s^2`, `m/s/s`, `M/SEC**2`, ...

/// Standard gravity used to convert records given in g, m/s² per g.
pub const G_TO_M_S2: f64 = 9.80665;

/// Units of acceleration a record may be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccelerationUnits {
    /// Multiples of standard gravity.
    G,
    /// m/s².
    MetresPerSecond2,
    /// cm/s² (gal).
    CentimetresPerSecond2,
}

impl AccelerationUnits {
    /// Parses `"g"`, `"m/s2"` or `"cm/s2"` (also `m/s^2`, `cm/s^2`, `gal`).
    pub fn parse(s: &str) -> Option<Self> {
        parse_token(s)
    }

    /// Factor to m/s².
    pub fn to_m_s2(self) -> f64 {
        match self {
            Self::G => G_TO_M_S2,
            Self::MetresPerSecond2 => 1.0,
            Self::CentimetresPerSecond2 => 0.01,
        }
    }

    /// Short name as used in scenarios.
    pub fn name(self) -> &'static str {
        match self {
            Self::G => "g",
            Self::MetresPerSecond2 => "m/s2",
            Self::CentimetresPerSecond2 => "cm/s2",
        }
    }
}

/// What a piece of text says about units.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Stated {
    /// Nothing about units.
    Nothing,
    /// These units.
    Units(AccelerationUnits),
    /// Units the reader does not know, as written.
    Unknown(String),
}

/// Reads one units token (`g`, `gal`, `cm/s2`, `cm/sec/sec`, `CM/S**2`, `m/s^2`, ...).
pub fn parse_token(token: &str) -> Option<AccelerationUnits> {
    let t = token
        .trim()
        .trim_matches(|c: char| matches!(c, '(' | ')' | '[' | ']' | ',' | '.' | ';' | ':'))
        .to_ascii_lowercase()
        .replace("**", "")
        .replace('^', "")
        .replace("sec", "s")
        .replace('²', "2");
    match t.as_str() {
        "g" | "gs" => Some(AccelerationUnits::G),
        "gal" | "gals" | "cm/s2" | "cm/s/s" | "cms2" | "cm/s*s" | "cm*s-2" | "cms-2" | "cm/ss" => {
            Some(AccelerationUnits::CentimetresPerSecond2)
        }
        "m/s2" | "m/s/s" | "ms2" | "m/s*s" | "m*s-2" | "ms-2" | "m/ss" => Some(AccelerationUnits::MetresPerSecond2),
        _ => None,
    }
}

/// Units stated in free text: after `UNITS OF` / `UNITS:` / `units=`, inside brackets
/// (`acc (g)`, `[cm/s2]`), or as a units-like word (`cm/sec^2`, `gal`) anywhere.
pub fn in_text(line: &str) -> Stated {
    let lower = line.to_ascii_lowercase();
    for key in ["units of", "units:", "units=", "unit:", "units "] {
        if let Some(at) = lower.find(key) {
            let rest = line[at + key.len()..].trim_start_matches([' ', '=', ':']);
            let token: String =
                rest.chars().take_while(|c| !c.is_whitespace() && *c != ',' && *c != '(' && *c != ';').collect();
            if token.is_empty() {
                continue;
            }
            return match parse_token(&token) {
                Some(u) => Stated::Units(u),
                None => Stated::Unknown(token),
            };
        }
    }
    let bracketed = lower.split(['(', '[']).skip(1).filter_map(|s| s.split([')', ']']).next());
    for inner in bracketed {
        if let Some(u) = parse_token(inner) {
            return Stated::Units(u);
        }
    }
    let words = lower.split(|c: char| c.is_whitespace() || c == ',' || c == ';');
    for w in words.filter(|w| w.contains('/') || *w == "gal" || *w == "gals") {
        if let Some(u) = parse_token(w) {
            return Stated::Units(u);
        }
    }
    Stated::Nothing
}

/// Every unit a line of free text mentions (each at most once): what [`in_text`] finds, every
/// bracketed or slashed unit, `gal`, and `in g` / `of g` / `(g)`. A line that names two
/// different units cannot tell which the samples are in.
pub fn mentions(line: &str) -> Vec<AccelerationUnits> {
    let mut found = Vec::new();
    let mut add = |u: AccelerationUnits| {
        if !found.contains(&u) {
            found.push(u);
        }
    };
    if let Stated::Units(u) = in_text(line) {
        add(u);
    }
    let lower = line.to_ascii_lowercase();
    for inner in lower.split(['(', '[']).skip(1).filter_map(|s| s.split([')', ']']).next()) {
        if let Some(u) = parse_token(inner) {
            add(u);
        }
    }
    let words: Vec<&str> =
        lower.split(|c: char| c.is_whitespace() || c == ',' || c == ';').filter(|w| !w.is_empty()).collect();
    for (i, w) in words.iter().enumerate() {
        let slashed = w.contains('/') || *w == "gal" || *w == "gals";
        let after_in = i > 0 && matches!(words[i - 1], "in" | "of" | "to" | "into" | "as") && parse_token(w).is_some();
        if slashed || after_in {
            if let Some(u) = parse_token(w) {
                add(u);
            }
        }
    }
    found
}

/// A units-like word (`cm/sec`, `ft/s2`, `in/s^2`: a length over a time) that is not an
/// acceleration unit seismic knows — a velocity, or other units — if the line holds one.
pub fn unknown_slashed(line: &str) -> Option<String> {
    line.split(|c: char| c.is_whitespace() || c == ',' || c == ';').find_map(|w| {
        let t = w.trim_matches(|c: char| matches!(c, '(' | ')' | '[' | ']' | '.' | ':' | '='));
        let (left, right) = t.split_once('/')?;
        let length = ["cm", "m", "mm", "ft", "in", "km", "mi"].contains(&left.to_ascii_lowercase().as_str());
        let time = right.to_ascii_lowercase().starts_with('s');
        (length && time && parse_token(t).is_none()).then(|| t.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use AccelerationUnits::*;

    #[test]
    fn every_spelling_the_agencies_write_is_read() {
        let cases = [
            ("ACCELERATION TIME SERIES IN UNITS OF G", G),
            ("ACCELERATION TIME SERIES IN UNITS OF GAL", CentimetresPerSecond2),
            ("UNITS OF CM/SEC/SEC", CentimetresPerSecond2),
            ("UNITS OF CM/S**2", CentimetresPerSecond2),
            ("UNITS OF CM/S/S", CentimetresPerSecond2),
            ("UNITS OF CM/SEC2", CentimetresPerSecond2),
            ("UNITS OF M/S/S", MetresPerSecond2),
            ("UNITS OF M/SEC**2", MetresPerSecond2),
            ("UNITS: cm/s^2", CentimetresPerSecond2),
            ("units=cm/sec2(04)", CentimetresPerSecond2),
            ("% Acc. in cm/sec^2 and dt=0.005 sec.", CentimetresPerSecond2),
            ("time (s), acc (g)", G),
            ("Max. Acc. (gal)", CentimetresPerSecond2),
        ];
        for (text, units) in cases {
            assert_eq!(in_text(text), Stated::Units(units), "{text}");
        }
        assert_eq!(in_text("unitsofgal"), Stated::Nothing);
        assert_eq!(in_text("IN UNITS OF FURLONGS"), Stated::Unknown("FURLONGS".into()));
        assert_eq!(in_text("ACCELERATION TIME SERIES"), Stated::Nothing);
        assert_eq!(mentions("% PGA = 0.10 g (0.98 m/s2); acceleration in g"), vec![MetresPerSecond2, G]);
        assert_eq!(mentions("# converted from cm/s2 to g"), vec![CentimetresPerSecond2, G]);
        assert_eq!(unknown_slashed("VELOCITY IN CM/SEC"), Some("CM/SEC".into()));
        assert_eq!(unknown_slashed("acc (ft/s2)"), Some("ft/s2".into()));
        assert_eq!(unknown_slashed("acc (cm/s2), 10/18/1989"), None);
        assert_eq!(
            mentions("%component (JMA Station - E-W). Acc. in cm/sec^2 and dt=0.005 sec."),
            vec![CentimetresPerSecond2]
        );
    }
}
