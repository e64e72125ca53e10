//! Sizes and durations in words, and byte counts parsed from the command
//! line (`8GiB`, `500MB`).

use super::GIB;

/// A byte count in words: "1.5 GiB".
pub fn bytes(b: f64) -> String {
    if !b.is_finite() {
        return format!("{b}");
    }
    const UNITS: [&str; 6] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = b;
    let mut u = 0;
    while v >= 1024.0 && u < UNITS.len() - 1 {
        v /= 1024.0;
        u += 1;
    }
    if u == 0 {
        format!("{v:.0} B")
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// A duration in words: "3.2 s", "4.1 min", "2.5 h", "12 days".
pub fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.1} s")
    } else if s < 7200.0 {
        format!("{:.1} min", s / 60.0)
    } else if s < 172_800.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.0} days", s / 86_400.0)
    }
}

/// Parse a byte count: `8GiB`, `500MB`, `2.5G`, `1e9` (bytes).
pub fn parse_bytes(text: &str) -> std::result::Result<f64, String> {
    let t = text.trim();
    // The unit is the trailing run of letters ("1e9" has none).
    let split = t.trim_end_matches(|c: char| c.is_ascii_alphabetic()).len();
    let (num, unit) = t.split_at(split);
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("\"{text}\": not a number of bytes (e.g. 8GiB, 500MB)"))?;
    let k = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kb" => 1e3,
        "kib" => 1024.0,
        "m" | "mb" => 1e6,
        "mib" => 1024.0 * 1024.0,
        "g" | "gb" => 1e9,
        "gib" => GIB,
        "t" | "tb" => 1e12,
        "tib" => GIB * 1024.0,
        u => {
            return Err(format!(
                "\"{text}\": unknown unit \"{u}\" (B, kB, MB, GB, TB, KiB, MiB, GiB, TiB)"
            ))
        }
    };
    let b = v * k;
    if b.is_finite() && b > 0.0 {
        Ok(b)
    } else {
        Err(format!("\"{text}\": must be a positive size"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_print() {
        assert_eq!(parse_bytes("8GiB").unwrap(), 8.0 * GIB);
        assert_eq!(parse_bytes("500 MB").unwrap(), 5e8);
        assert_eq!(parse_bytes("1e9").unwrap(), 1e9);
        assert!(parse_bytes("-1G").is_err());
        assert!(parse_bytes("nanG").is_err());
        assert!(parse_bytes("3 parsecs").is_err());
        assert_eq!(bytes(1.5 * GIB), "1.5 GiB");
        assert_eq!(duration(7.0 * 86_400.0), "7 days");
    }
}
