//! The plot frame in pixels and geometric clipping against it: every data
//! primitive is cut to the plotting rectangle before it reaches a backend,
//! so PNG and SVG agree and nothing is drawn across axes, labels or title.
//!
//! Segments are clipped with Liang–Barsky (a line leaving the frame ends on
//! the frame), polygons with Sutherland–Hodgman, rectangles by
//! intersection; markers are kept only when they fit inside entirely.

/// A point in backend pixels (x right, y down), before rounding.
pub(crate) type Px = (f64, f64);

/// An axis-aligned pixel rectangle, `x0 <= x1`, `y0 <= y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PxRect {
    pub(crate) x0: f64,
    pub(crate) y0: f64,
    pub(crate) x1: f64,
    pub(crate) y1: f64,
}

impl PxRect {
    /// Whether `p` lies inside or on the border.
    pub(crate) fn contains(&self, (x, y): Px) -> bool {
        (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
    }

    /// The rectangle shrunk by `d` on every side (empty rectangles collapse
    /// to their centre).
    pub(crate) fn inset(&self, d: f64) -> PxRect {
        let cx = (self.x0 + self.x1) / 2.0;
        let cy = (self.y0 + self.y1) / 2.0;
        PxRect {
            x0: (self.x0 + d).min(cx),
            y0: (self.y0 + d).min(cy),
            x1: (self.x1 - d).max(cx),
            y1: (self.y1 - d).max(cy),
        }
    }

    /// Whether two rectangles share interior area.
    pub(crate) fn overlaps(&self, o: &PxRect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
}

/// One axis of a frame: the data range shown and whether it is logarithmic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    /// Smallest value shown (data units, > 0 on a log axis).
    pub(crate) lo: f64,
    /// Largest value shown.
    pub(crate) hi: f64,
    /// Logarithmic axis.
    pub(crate) log: bool,
}

impl Axis {
    /// The coordinate plotters works in: the value itself, or its log10.
    pub(crate) fn t(&self, v: f64) -> f64 {
        if self.log {
            v.log10()
        } else {
            v
        }
    }

    /// The visible range in plotters' coordinate.
    pub(crate) fn t_range(&self) -> (f64, f64) {
        (self.t(self.lo), self.t(self.hi))
    }

    /// Position of `v` along the axis: 0 at `lo`, 1 at `hi`; `None` for a
    /// value a log axis cannot show.
    fn frac(&self, v: f64) -> Option<f64> {
        if self.log && (v.is_nan() || v <= 0.0) {
            return None;
        }
        let (a, b) = self.t_range();
        let f = (self.t(v) - a) / (b - a);
        f.is_finite().then_some(f)
    }
}

/// The plotting rectangle and the data ranges it shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    /// Plotting rectangle in backend pixels.
    pub(crate) rect: PxRect,
    /// Horizontal axis.
    pub(crate) x: Axis,
    /// Vertical axis (drawn upwards).
    pub(crate) y: Axis,
}

impl Frame {
    /// Data point to pixels (unbounded: far-out points map far outside).
    pub(crate) fn px(&self, (x, y): (f64, f64)) -> Option<Px> {
        let fx = self.x.frac(x)?;
        let fy = self.y.frac(y)?;
        let r = &self.rect;
        Some((r.x0 + fx * (r.x1 - r.x0), r.y1 - fy * (r.y1 - r.y0)))
    }

    /// A data polyline in pixels; points a log axis cannot show break it.
    pub(crate) fn polyline(&self, pts: impl IntoIterator<Item = (f64, f64)>) -> Vec<Vec<Px>> {
        let mut runs = vec![Vec::new()];
        for p in pts {
            match self.px(p) {
                Some(q) => runs.last_mut().expect("never empty").push(q),
                None => runs.push(Vec::new()),
            }
        }
        runs.retain(|r| !r.is_empty());
        runs
    }
}

/// Liang–Barsky clipping of segment `a`-`b` to `r`: the visible part, and
/// whether it stops short of `b` (the segment leaves the rectangle).
pub(crate) fn clip_segment(a: Px, b: Px, r: &PxRect) -> Option<(Px, Px, bool)> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-dx, a.0 - r.x0),
        (dx, r.x1 - a.0),
        (-dy, a.1 - r.y0),
        (dy, r.y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 || !(t0.is_finite() && t1.is_finite()) {
        return None;
    }
    let at = |t: f64| (a.0 + t * dx, a.1 + t * dy);
    let (p0, p1) = (at(t0), at(t1));
    // Rounding can put a point a hair outside; pin it to the border.
    let pin = |(x, y): Px| (x.clamp(r.x0, r.x1), y.clamp(r.y0, r.y1));
    Some((pin(p0), pin(p1), t1 < 1.0))
}

/// Splits a pixel polyline into the runs visible inside `r`. A single point
/// is kept when it lies inside.
pub(crate) fn clip_polyline(pts: &[Px], r: &PxRect) -> Vec<Vec<Px>> {
    if pts.len() == 1 {
        return if r.contains(pts[0]) {
            vec![pts.to_vec()]
        } else {
            Vec::new()
        };
    }
    let mut runs = Vec::new();
    let mut cur: Vec<Px> = Vec::new();
    for w in pts.windows(2) {
        match clip_segment(w[0], w[1], r) {
            None => {
                if !cur.is_empty() {
                    runs.push(std::mem::take(&mut cur));
                }
            }
            Some((a, b, leaves)) => {
                if cur.last() != Some(&a) {
                    if !cur.is_empty() {
                        runs.push(std::mem::take(&mut cur));
                    }
                    cur.push(a);
                }
                cur.push(b);
                if leaves {
                    runs.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// Sutherland–Hodgman clipping of a polygon to `r` (empty when nothing of
/// it is inside).
pub(crate) fn clip_polygon(poly: &[Px], r: &PxRect) -> Vec<Px> {
    type Inside = fn(Px, &PxRect) -> bool;
    type Cut = fn(Px, Px, &PxRect) -> Px;
    let edges: [(Inside, Cut); 4] = [
        (|p, r| p.0 >= r.x0, |a, b, r| lerp_x(a, b, r.x0)),
        (|p, r| p.0 <= r.x1, |a, b, r| lerp_x(a, b, r.x1)),
        (|p, r| p.1 >= r.y0, |a, b, r| lerp_y(a, b, r.y0)),
        (|p, r| p.1 <= r.y1, |a, b, r| lerp_y(a, b, r.y1)),
    ];
    let mut out: Vec<Px> = poly.to_vec();
    for (inside, cut) in edges {
        if out.is_empty() {
            break;
        }
        let input = std::mem::take(&mut out);
        for (i, &cur) in input.iter().enumerate() {
            let prev = input[(i + input.len() - 1) % input.len()];
            match (inside(cur, r), inside(prev, r)) {
                (true, true) => out.push(cur),
                (true, false) => {
                    out.push(cut(prev, cur, r));
                    out.push(cur);
                }
                (false, true) => out.push(cut(prev, cur, r)),
                (false, false) => {}
            }
        }
    }
    let pin = |(x, y): Px| (x.clamp(r.x0, r.x1), y.clamp(r.y0, r.y1));
    out.into_iter().map(pin).collect()
}

/// The point of `a`-`b` with the given x.
fn lerp_x(a: Px, b: Px, x: f64) -> Px {
    let t = if b.0 == a.0 {
        0.0
    } else {
        (x - a.0) / (b.0 - a.0)
    };
    (x, a.1 + t * (b.1 - a.1))
}

/// The point of `a`-`b` with the given y.
fn lerp_y(a: Px, b: Px, y: f64) -> Px {
    let t = if b.1 == a.1 {
        0.0
    } else {
        (y - a.1) / (b.1 - a.1)
    };
    (a.0 + t * (b.0 - a.0), y)
}

/// The part of the rectangle spanned by corners `a`, `b` inside `r`.
pub(crate) fn clip_rect(a: Px, b: Px, r: &PxRect) -> Option<(Px, Px)> {
    let (x0, x1) = (a.0.min(b.0).max(r.x0), a.0.max(b.0).min(r.x1));
    let (y0, y1) = (a.1.min(b.1).max(r.y0), a.1.max(b.1).min(r.y1));
    (x0 < x1 && y0 < y1).then_some(((x0, y0), (x1, y1)))
}

/// Cuts a polyline into dashes following `pattern` (alternating on and
/// off lengths in pixels, an even number of them); an empty pattern keeps
/// the line whole.
pub(crate) fn dash(run: &[Px], pattern: &[f64]) -> Vec<Vec<Px>> {
    if pattern.len() < 2 || pattern.iter().any(|&l| l <= 0.0) || run.len() < 2 {
        return vec![run.to_vec()];
    }
    let mut out = Vec::new();
    let mut cur: Vec<Px> = vec![run[0]];
    let (mut k, mut left) = (0usize, pattern[0]);
    for w in run.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut seg = (b.0 - a.0).hypot(b.1 - a.1);
        while seg > left {
            let t = left / seg;
            let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if k % 2 == 0 {
                cur.push(p);
                out.push(std::mem::take(&mut cur));
            } else {
                cur = vec![p];
            }
            seg -= left;
            a = p;
            k = (k + 1) % pattern.len();
            left = pattern[k];
        }
        left -= seg;
        if k % 2 == 0 {
            cur.push(b);
        }
    }
    if k % 2 == 0 && cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Rounds a clipped pixel point for a backend.
pub(crate) fn round(p: Px) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: PxRect = PxRect {
        x0: 0.0,
        y0: 0.0,
        x1: 10.0,
        y1: 10.0,
    };

    #[test]
    fn clip_polyline_splits_at_frame_edges() {
        // in -> out -> back in
        let runs = clip_polyline(&[(5.0, 5.0), (20.0, 5.0), (5.0, 6.0)], &R);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0], vec![(5.0, 5.0), (10.0, 5.0)]);
        assert!((runs[1][0].0 - 10.0).abs() < 1e-12);
        assert_eq!(*runs[1].last().unwrap(), (5.0, 6.0));
        assert!(clip_polyline(&[(50.0, 50.0), (60.0, 60.0)], &R).is_empty());
    }

    #[test]
    fn clip_segment_keeps_the_visible_chord_of_a_line_crossing_the_frame() {
        let (a, b, leaves) = clip_segment((-1e9, 5.0), (1e9, 5.0), &R).unwrap();
        let near = |p: Px, q: Px| (p.0 - q.0).abs() < 1e-6 && (p.1 - q.1).abs() < 1e-6;
        assert!(
            near(a, (0.0, 5.0)) && near(b, (10.0, 5.0)) && leaves,
            "{a:?} {b:?}"
        );
        assert!(clip_segment((-5.0, -5.0), (-1.0, 20.0), &R).is_none());
    }

    #[test]
    fn clip_polygon_cuts_a_band_to_the_frame() {
        let poly = [(-5.0, 2.0), (15.0, 2.0), (15.0, 8.0), (-5.0, 8.0)];
        let out = clip_polygon(&poly, &R);
        assert!(!out.is_empty());
        assert!(out.iter().all(|&p| R.contains(p)), "{out:?}");
        assert!(clip_polygon(&[(20.0, 20.0), (30.0, 20.0), (30.0, 30.0)], &R).is_empty());
    }

    #[test]
    fn clip_rect_intersects_or_vanishes() {
        assert_eq!(
            clip_rect((2.0, -5.0), (4.0, 20.0), &R),
            Some(((2.0, 0.0), (4.0, 10.0)))
        );
        assert_eq!(clip_rect((12.0, 1.0), (14.0, 2.0), &R), None);
    }

    #[test]
    fn dash_alternates_on_and_off_lengths() {
        let d = dash(&[(0.0, 0.0), (20.0, 0.0)], &[4.0, 2.0]);
        assert_eq!(d.len(), 4, "{d:?}");
        assert_eq!(d[0], vec![(0.0, 0.0), (4.0, 0.0)]);
        assert_eq!(d[1][0], (6.0, 0.0));
        assert_eq!(dash(&[(0.0, 0.0), (3.0, 0.0)], &[]).len(), 1);
    }

    #[test]
    fn frame_maps_log_axes_by_decades_and_breaks_at_non_positive_values() {
        let f = Frame {
            rect: PxRect {
                x0: 0.0,
                y0: 0.0,
                x1: 100.0,
                y1: 100.0,
            },
            x: Axis {
                lo: 0.0,
                hi: 10.0,
                log: false,
            },
            y: Axis {
                lo: 1.0,
                hi: 100.0,
                log: true,
            },
        };
        assert_eq!(f.px((5.0, 10.0)), Some((50.0, 50.0)));
        assert_eq!(f.px((0.0, 0.0)), None);
        assert_eq!(f.polyline([(0.0, 1.0), (1.0, -1.0), (2.0, 10.0)]).len(), 2);
    }
}
