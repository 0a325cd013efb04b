//! Packets of a vendor IMU log that are not measurements, and the ones that never arrived.
//!
//! - A packet whose accelerometer and gyro values are all exactly zero is not a measurement
//!   (the Movella DOT writes its packet 0 so): a real sensor's noise never gives six zeros.
//! - Lost packets: where the packet counter steps by more than one between two rows (modulo
//!   `imu.packet_wrap`), beyond the rows this import dropped itself.
//! - The longest interval between kept samples; one longer than `imu.max_gap_s` is an error
//!   naming the packets (lines) on either side: the navigators integrate across it.

use anyhow::{bail, Result};
use std::path::Path;

/// Rows of a log: (file line, values: time, accelerometer x y z, gyro x y z, packet counter?).
pub type Rows = Vec<(u64, Vec<f64>)>;

/// The rows without all-zero packets, and the lines of the dropped ones.
pub fn drop_zero(rows: Rows) -> (Rows, Vec<u64>) {
    let mut zero = Vec::new();
    let kept = rows
        .into_iter()
        .filter(|(l, r)| {
            let z = r[1..7].iter().all(|&x| x == 0.0);
            if z {
                zero.push(*l);
            }
            !z
        })
        .collect();
    (kept, zero)
}

/// What the gaps of a log say.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Gaps {
    /// Packets missing from the counter's sequence.
    pub lost: usize,
    /// The longest run of missing packets.
    pub longest_packets: usize,
    /// The longest interval between kept samples \[s\].
    pub longest_s: f64,
}

/// The gaps of the kept `rows` at `times` (seconds); the packet counter, when mapped, is the
/// eighth value of a row.
///
/// # Errors
/// An interval longer than `max_gap_s`, naming the lines on either side.
pub fn gaps(
    path: &Path,
    rows: &Rows,
    times: &[f64],
    wrap: Option<f64>,
    max_gap_s: f64,
) -> Result<Gaps> {
    let mut g = Gaps::default();
    for k in 1..rows.len() {
        let dt = times[k] - times[k - 1];
        if dt > g.longest_s {
            g.longest_s = dt;
        }
        if dt > max_gap_s {
            bail!(
                "{}: a gap of {dt:.3} s between lines {} and {} (more than imu.max_gap_s = {max_gap_s} s): the log lost data there",
                path.display(),
                rows[k - 1].0,
                rows[k].0
            );
        }
        if let (Some(a), Some(b)) = (rows[k - 1].1.get(7), rows[k].1.get(7)) {
            let mut step = b - a;
            if let Some(w) = wrap {
                step = step.rem_euclid(w);
            }
            // rows this import dropped between the two are not lost packets
            let between = (rows[k].0 - rows[k - 1].0).saturating_sub(1) as f64;
            let lost = (step - 1.0 - between).max(0.0).round() as usize;
            g.lost += lost;
            g.longest_packets = g.longest_packets.max(lost);
        }
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(line: u64, t: f64, packet: f64, zero: bool) -> (u64, Vec<f64>) {
        let v = if zero { 0.0 } else { 1.0 };
        (line, vec![t, v, v, v, v, v, v, packet])
    }

    #[test]
    fn zero_packets_are_dropped_and_lost_packets_counted() {
        let rows = vec![
            row(3, 0.0, 0.0, true),
            row(4, 0.01, 1.0, false),
            row(5, 0.02, 2.0, false),
            // line 6 was dropped by the reader (not lost)
            row(7, 0.04, 4.0, false),
            // packets 5..=7 lost
            row(8, 0.08, 8.0, false),
            row(9, 0.09, 65535.0, false),
            row(10, 0.10, 0.0, false),
        ];
        let (rows, zero) = drop_zero(rows);
        assert_eq!(zero, vec![3]);
        let times: Vec<f64> = rows.iter().map(|r| r.1[0]).collect();
        // 65535 after 8 with wrap 65536 is a step of 65527: lost; then 0 after 65535 is one step
        let g = gaps(Path::new("f"), &rows, &times, Some(65536.0), 1.0).unwrap();
        assert_eq!(g.longest_packets, 65526);
        assert_eq!(g.lost, 3 + 65526);
        assert!((g.longest_s - 0.04).abs() < 1e-12);
    }

    #[test]
    fn a_gap_longer_than_the_limit_names_the_lines() {
        let rows = vec![row(3, 0.0, 0.0, false), row(4, 2.0, 1.0, false)];
        let e = gaps(Path::new("log.csv"), &rows, &[0.0, 2.0], None, 1.0).unwrap_err();
        let e = e.to_string();
        assert!(
            e.contains("lines 3 and 4") && e.contains("max_gap_s"),
            "{e}"
        );
    }
}
