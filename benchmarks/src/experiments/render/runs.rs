//! Run names as the report shows many of them: grouped by what they share (the mission of
//! `g_4` and `g_5`, before the last separator) and written compactly (`a_1..a_5, b_2`).
//!
//! Nothing here knows a naming scheme: a name splits at its last `_`, `-` or `.` into a prefix
//! and a suffix, and a range is a run of consecutive trailing integers behind one stem.

/// The characters that separate what runs share from what tells them apart.
const SEPARATORS: [char; 3] = ['_', '-', '.'];

/// Fewest consecutive runs written as a range (`a_1..a_3`); two are listed (`a_1, a_2`).
const MIN_RANGE: usize = 3;

/// `name` split at its last separator into a prefix and a suffix, both non-empty (`g_4` into
/// `g` and `4`); `None` without one.
pub fn split_name(name: &str) -> Option<(&str, &str)> {
    let i = name.rfind(SEPARATORS)?;
    let (prefix, suffix) = (&name[..i], &name[i + 1..]);
    (!prefix.is_empty() && !suffix.is_empty()).then_some((prefix, suffix))
}

/// The runs grouped by their prefix (groups in order of first appearance, runs in their order
/// within a group), when grouping says something: every name has a prefix, at least two
/// groups, and at least one group holds several runs. `None` otherwise (names without a
/// separator, every run in a group of its own, or all in one).
pub fn groups(names: &[String]) -> Option<Vec<(String, Vec<String>)>> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for name in names {
        let (prefix, _) = split_name(name)?;
        match out.iter_mut().find(|(p, _)| p == prefix) {
            Some((_, runs)) => runs.push(name.clone()),
            None => out.push((prefix.to_string(), vec![name.clone()])),
        }
    }
    (out.len() >= 2 && out.len() < names.len()).then_some(out)
}

/// A name as its stem and trailing integer with its digit count (`a_12` as `a_`, 12, 2);
/// `None` without a trailing integer.
fn numbered(name: &str) -> Option<(&str, u64, usize)> {
    let digits = name.chars().rev().take_while(char::is_ascii_digit).count();
    if digits == 0 || digits == name.len() {
        return None;
    }
    let (stem, number) = name.split_at(name.len() - digits);
    Some((stem, number.parse().ok()?, digits))
}

/// `hit` (a subset of `all`) written compactly: `all N runs` when it is all of them (and more
/// than one), else [`ranges`].
pub fn compress(hit: &[String], all: &[String]) -> String {
    if all.len() > 1 && all.iter().all(|n| hit.contains(n)) {
        return format!("all {} runs", all.len());
    }
    ranges(hit, all)
}

/// The names of `hit` in the order of `all`, runs of [`MIN_RANGE`] or more consecutive
/// numbers behind one stem written as ranges (`a_1..a_5, b_2`).
pub fn ranges(hit: &[String], all: &[String]) -> String {
    let ordered: Vec<&String> = all.iter().filter(|n| hit.contains(n)).collect();
    let mut pieces: Vec<String> = Vec::new();
    let mut i = 0;
    while i < ordered.len() {
        let mut j = i + 1;
        if let Some((stem, first, width)) = numbered(ordered[i]) {
            while j < ordered.len()
                && numbered(ordered[j]) == Some((stem, first + (j - i) as u64, width))
            {
                j += 1;
            }
        }
        if j - i >= MIN_RANGE {
            pieces.push(format!("{}..{}", ordered[i], ordered[j - 1]));
        } else {
            pieces.extend(ordered[i..j].iter().map(|s| s.to_string()));
        }
        i = j;
    }
    pieces.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn a_name_splits_at_its_last_separator() {
        assert_eq!(split_name("g_4"), Some(("g", "4")));
        assert_eq!(
            split_name("2024-05-01_run.3"),
            Some(("2024-05-01_run", "3"))
        );
        assert_eq!(split_name("R2"), None);
        assert_eq!(split_name("_4"), None);
        assert_eq!(split_name("g_"), None);
    }

    #[test]
    fn runs_group_by_prefix_only_when_several_share_one() {
        let g = groups(&names(&["g_4", "h_1", "g_5", "h_2"])).unwrap();
        assert_eq!(
            g,
            [
                ("g".to_string(), names(&["g_4", "g_5"])),
                ("h".to_string(), names(&["h_1", "h_2"]))
            ]
        );
        // no separator, each alone, or all in one group: no grouping
        assert_eq!(groups(&names(&["R2", "R3", "R5"])), None);
        assert_eq!(groups(&names(&["a_1", "b_1", "c_1"])), None);
        assert_eq!(groups(&names(&["run_1", "run_2"])), None);
        assert_eq!(groups(&names(&["a_1", "a_2", "R3"])), None);
    }

    #[test]
    fn consecutive_runs_become_ranges_in_the_datasets_order() {
        let all = names(&[
            "a_1", "a_2", "a_3", "a_4", "a_5", "b_1", "b_2", "b_3", "R9", "R10",
        ]);
        let hit = names(&["b_2", "a_1", "a_3", "a_2", "a_4", "a_5", "R9", "R10"]);
        assert_eq!(compress(&hit, &all), "a_1..a_5, b_2, R9, R10");
        assert_eq!(compress(&names(&["a_1", "a_2"]), &all), "a_1, a_2");
        assert_eq!(compress(&all, &all), "all 10 runs");
        assert_eq!(ranges(&all, &all), "a_1..a_5, b_1..b_3, R9, R10");
        assert_eq!(compress(&names(&["x"]), &names(&["x"])), "x");
        // another width is another name scheme: no range across a_9 and a_010
        let wide = names(&["a_8", "a_9", "a_010"]);
        assert_eq!(
            compress(&wide[..], &names(&["a_8", "a_9", "a_010", "q"])),
            "a_8, a_9, a_010"
        );
    }
}
