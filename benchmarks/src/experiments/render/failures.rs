//! Failures grouped by method and reason, with the runs each hit: a method that cannot work on
//! any run of a dataset (MoRPI on a path without periodic peaks) is listed once, not once per
//! run, and its cells in the per-run tables carry a short mark.

use super::runs::compress;
use crate::experiments::results::{Failure, Group, PartResults};
use reports::Section;

/// The mark of a failed run in a per-run table (the reason is in the failures list).
pub const FAILED: &str = "failed";

/// The failures of one method for one reason.
#[derive(Debug)]
pub struct FailureGroup<'a> {
    /// Method display name.
    pub method: &'a str,
    /// The reason without the where and without the run's own numbers: the innermost cause up
    /// to its first `": "` (`no periodic peaks in f_y [m/s^2]`).
    pub reason: &'a str,
    /// The runs it hit, in order of first appearance, without repeats.
    pub runs: Vec<String>,
    /// The first of them (its full text stands for the others).
    pub first: &'a Failure,
}

/// The reason of a failure as [`FailureGroup::reason`].
fn reason_of(f: &Failure) -> &str {
    f.cause.split(": ").next().unwrap_or(&f.cause)
}

/// `failures` grouped by method and reason, in order of first appearance.
pub fn grouped<'a>(failures: impl IntoIterator<Item = &'a Failure>) -> Vec<FailureGroup<'a>> {
    let mut out: Vec<FailureGroup<'a>> = Vec::new();
    for f in failures {
        let reason = reason_of(f);
        match out
            .iter_mut()
            .find(|g| g.method == f.method && g.reason == reason)
        {
            Some(g) => {
                if !g.runs.contains(&f.trajectory) {
                    g.runs.push(f.trajectory.clone());
                }
            }
            None => out.push(FailureGroup {
                method: &f.method,
                reason,
                runs: vec![f.trajectory.clone()],
                first: f,
            }),
        }
    }
    out
}

/// One note per method and reason for the cells marked [`FAILED`] in `group`'s tables:
/// `Failed: MoRPI-A on a_1..a_5, b_2 (6 of 20 runs): no periodic peaks in f_y [m/s^2].`
pub fn table_notes(group: &Group) -> Vec<String> {
    grouped(&group.failures)
        .iter()
        .map(|g| {
            let runs = compress(&g.runs, &group.test);
            let count = if g.runs.len() == group.test.len() {
                String::new()
            } else {
                format!(" ({} of {} runs)", g.runs.len(), group.test.len())
            };
            format!("Failed: {} on {runs}{count}: {}.", g.method, g.reason)
        })
        .collect()
}

/// The methods that could not run in `part`, each method and reason once with the runs it hit
/// and the whole error of the first (the others differ in the run and its numbers).
pub fn notes_paragraph(part: &PartResults, s: Section) -> Section {
    let mut all: Vec<String> = Vec::new();
    for g in &part.groups {
        for t in &g.test {
            if !all.contains(t) {
                all.push(t.clone());
            }
        }
    }
    let groups = grouped(part.groups.iter().flat_map(|g| &g.failures));
    let lines: Vec<String> = if groups.is_empty() {
        // results stored before failures were kept per group hold only the notes
        part.notes.clone()
    } else {
        groups
            .iter()
            .map(|g| {
                let runs = compress(&g.runs, &all);
                if g.runs.len() == 1 {
                    format!("{} on {runs}: {}", g.method, g.first.reason)
                } else if g.runs.len() == all.len() {
                    format!(
                        "{} on {runs}; on {}: {}",
                        g.method, g.first.trajectory, g.first.reason
                    )
                } else {
                    format!(
                        "{} on {runs} ({} runs); on {}: {}",
                        g.method,
                        g.runs.len(),
                        g.first.trajectory,
                        g.first.reason
                    )
                }
            })
            .collect()
    };
    if lines.is_empty() {
        return s;
    }
    let mut text = String::from("Methods that could not run:\n\n");
    for n in &lines {
        text.push_str(&format!("- {n}\n"));
    }
    s.paragraph(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn failure(method: &str, run: &str, sigma: f64) -> Failure {
        let cause = format!("no periodic peaks in f_y [m/s^2]: none stands out, sigma {sigma}");
        Failure {
            method: method.into(),
            trajectory: run.into(),
            reason: format!("{method} on {run}: {cause}"),
            cause,
        }
    }

    #[test]
    fn a_reason_repeated_on_many_runs_is_listed_once_with_its_runs() {
        let test: Vec<String> = ["a_1", "a_2", "a_3", "b_1", "b_2"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let mut g = Group::new("primary", vec![], test.clone());
        for (i, t) in test.iter().enumerate() {
            g.failures.push(failure("MoRPI-A", t, i as f64));
        }
        g.failures.push(failure("MoRPI-G", "b_2", 0.5));
        assert_eq!(
            table_notes(&g),
            [
                "Failed: MoRPI-A on all 5 runs: no periodic peaks in f_y [m/s^2].",
                "Failed: MoRPI-G on b_2 (1 of 5 runs): no periodic peaks in f_y [m/s^2]."
            ]
        );
        g.failures.remove(4);
        assert!(table_notes(&g)[0].contains("on a_1..a_3, b_1 (4 of 5 runs)"));
    }
}
