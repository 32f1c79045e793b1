//! The seeds of `train --seeds LIST`: distinct seeds and ascending ranges, counted
//! without listing them.

use std::fmt;
use std::ops::RangeInclusive;

/// At most this many seeds in one `--seeds` list: every seed's results are kept
/// until the batch ends, so that they are written in the order of the list.
pub(crate) const MAX_SEEDS: u128 = 10_000;

/// A list of distinct seeds, `1-8`, `5`, `1,4,7` or `1-3,10-12`, as ranges in the
/// order written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct SeedList {
    text: String,
    ranges: Vec<RangeInclusive<u64>>,
}

impl SeedList {
    /// How many seeds the list holds, counted without listing them.
    pub(crate) fn count(&self) -> u128 {
        self.ranges
            .iter()
            .map(|r| u128::from(*r.end()) - u128::from(*r.start()) + 1)
            .sum()
    }

    /// The seeds in the order of the list.
    pub(crate) fn seeds(&self) -> impl Iterator<Item = u64> + '_ {
        self.ranges.iter().flat_map(Clone::clone)
    }
}

impl fmt::Display for SeedList {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

/// One seed of a list, or a range's end, `word` of the item `part`.
fn parse_seed(word: &str, part: &str) -> Result<u64, String> {
    let within = if word == part {
        String::new()
    } else {
        format!(" (in `{part}`)")
    };
    if !word.is_empty() && word.bytes().all(|b| b.is_ascii_digit()) {
        word.parse::<u64>()
            .map_err(|_| format!("{word}{within} is beyond the largest seed, {}", u64::MAX))
    } else {
        Err(format!(
            "`{word}`{within} is not a seed (a whole number from 0 to {})",
            u64::MAX
        ))
    }
}

/// Parses `--seeds`: comma-separated seeds and inclusive ascending ranges `A-B`,
/// each seed at most once, at most [`MAX_SEEDS`] seeds. clap names the option in
/// front of the message.
pub(crate) fn parse_seed_list(text: &str) -> Result<SeedList, String> {
    if text.trim().is_empty() {
        return Err("an empty list; give seeds such as 1-8, 5, 1,4,7 or 1-3,10-12".to_owned());
    }
    let mut ranges = Vec::new();
    for part in text.split(',') {
        let part = part.trim();
        if part.is_empty() {
            return Err(format!("`{text}` has an empty item between commas"));
        }
        let (start, end) = match part.split_once('-') {
            Some((a, b)) => (parse_seed(a.trim(), part)?, parse_seed(b.trim(), part)?),
            None => {
                let seed = parse_seed(part, part)?;
                (seed, seed)
            }
        };
        if start > end {
            return Err(format!(
                "`{part}` is a descending range; write it {end}-{start}"
            ));
        }
        ranges.push(start..=end);
    }
    let mut sorted: Vec<&RangeInclusive<u64>> = ranges.iter().collect();
    sorted.sort_by_key(|r| *r.start());
    for pair in sorted.windows(2) {
        if pair[1].start() <= pair[0].end() {
            return Err(format!("seed {} is listed twice", pair[1].start()));
        }
    }
    let list = SeedList {
        text: text.to_owned(),
        ranges,
    };
    let count = list.count();
    if count > MAX_SEEDS {
        return Err(format!(
            "{count} seeds; at most {MAX_SEEDS} seeds per command"
        ));
    }
    Ok(list)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Vec<u64>, String> {
        parse_seed_list(text).map(|l| l.seeds().collect())
    }

    #[test]
    fn lists_and_ranges_keep_the_order_written() {
        assert_eq!(parse("1-8"), Ok((1..=8).collect()));
        assert_eq!(parse("5"), Ok(vec![5]));
        assert_eq!(parse("1,4,7"), Ok(vec![1, 4, 7]));
        assert_eq!(parse("10-12,1-3"), Ok(vec![10, 11, 12, 1, 2, 3]));
        assert_eq!(parse("0-0"), Ok(vec![0]));
        let top = u64::MAX;
        assert_eq!(parse(&format!("{top}")), Ok(vec![top]));
        assert_eq!(parse(&format!("{}-{top}", top - 1)), Ok(vec![top - 1, top]));
    }

    #[test]
    fn counts_without_listing() {
        let list = parse_seed_list("1-3,10-12,20").expect("a list");
        assert_eq!(list.count(), 7);
        assert_eq!(list.count(), list.seeds().count() as u128);
    }

    #[test]
    fn bad_lists_name_the_bad_part() {
        for (text, needle) in [
            ("", "empty"),
            (" ", "empty"),
            ("1,,3", "empty item"),
            ("8-1", "`8-1` is a descending range"),
            ("1,2,1", "seed 1 is listed twice"),
            ("1-5,3-9", "seed 3 is listed twice"),
            ("3-9,1-3", "seed 3 is listed twice"),
            ("1-1e12", "`1e12` (in `1-1e12`) is not a seed"),
            ("x", "`x` is not a seed"),
            ("-3", "`` (in `-3`) is not a seed"),
            ("1-2-3", "`2-3` (in `1-2-3`) is not a seed"),
            ("18446744073709551616", "beyond the largest seed"),
            ("0-18446744073709551616", "beyond the largest seed"),
            (
                "0-18446744073709551615",
                "18446744073709551616 seeds; at most 10000",
            ),
            ("1-10001", "10001 seeds"),
        ] {
            match parse_seed_list(text) {
                Ok(list) => panic!("{text:?} parsed as {list:?}"),
                Err(e) => assert!(e.contains(needle), "{text:?}: {e}"),
            }
        }
        assert!(parse_seed_list("1-10000").is_ok());
    }
}
