//! Marching squares on a rectilinear grid: iso-lines ([`isolines`]) and the filled bands
//! between two levels ([`band_polygons`]).
//!
//! The field is taken as linear along every grid edge: an iso-line crosses the edge between
//! nodes `a` and `b` (one with `z < level`, the other with `z >= level`) at
//! `a + (level - z_a) / (z_b - z_a) (b - a)`, and inside a cell the crossings are joined by
//! straight segments. The crossing on an edge is computed from that edge alone, so the two
//! cells sharing it produce the same point bit for bit, and segments are chained into
//! polylines through their shared edges (closed loops end on their first point). A saddle
//! cell (diagonal corners on the same side, the two diagonals on opposite sides) is resolved
//! by the mean of its four corners, the usual choice: the corners on the mean's side are
//! connected. A cell with a NaN corner has no segments (a hole in the lines).
//!
//! Bands are cut from each cell by clipping the cell polygon (Sutherland-Hodgman, with the same
//! edge interpolation) against `z >= lo` and `z <= hi`, so band boundaries run through the same
//! edge crossings as the iso-lines. A cell that is a saddle for some level is first split into
//! four triangles about its centre (value: the corner mean), which gives the same topology as
//! the iso-lines' saddle rule; the band edge then bends at the cell's diagonals where the
//! iso-line is straight, a sub-cell difference.

use std::collections::HashMap;

/// An edge of the grid: horizontal `(ix, iy)-(ix+1, iy)` or vertical `(ix, iy)-(ix, iy+1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Edge {
    H(usize, usize),
    V(usize, usize),
}

/// Marching squares: the iso-lines of `z` at `level` as polylines in `(x, y)` data
/// coordinates. `z[iy][ix]` is the value at `(x[ix], y[iy])`; cells with a NaN corner, and
/// cells outside the shape of `z`, are skipped. A node with `z == level` counts as above the
/// level. A level outside the range of `z` gives no lines.
pub fn isolines(x: &[f64], y: &[f64], z: &[Vec<f64>], level: f64) -> Vec<Vec<(f64, f64)>> {
    let value = |ix: usize, iy: usize| -> f64 {
        z.get(iy)
            .and_then(|row| row.get(ix))
            .copied()
            .unwrap_or(f64::NAN)
    };
    let point = |e: Edge| -> (f64, f64) {
        let ((ax, ay), (bx, by)) = match e {
            Edge::H(ix, iy) => ((ix, iy), (ix + 1, iy)),
            Edge::V(ix, iy) => ((ix, iy), (ix, iy + 1)),
        };
        let (za, zb) = (value(ax, ay), value(bx, by));
        let t = ((level - za) / (zb - za)).clamp(0.0, 1.0);
        let (pa, pb) = ((x[ax], y[ay]), (x[bx], y[by]));
        (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))
    };
    if !level.is_finite() || x.len() < 2 || y.len() < 2 {
        return Vec::new();
    }

    // Segments, each a pair of edges.
    let mut segments: Vec<(Edge, Edge)> = Vec::new();
    for iy in 0..y.len() - 1 {
        for ix in 0..x.len() - 1 {
            // Corners counter-clockwise from bottom-left.
            let c = [
                value(ix, iy),
                value(ix + 1, iy),
                value(ix + 1, iy + 1),
                value(ix, iy + 1),
            ];
            if c.iter().any(|v| !v.is_finite()) {
                continue;
            }
            let above = c.map(|v| v >= level);
            // Cell edges, edge k from corner k to corner k+1.
            let edges = [
                Edge::H(ix, iy),
                Edge::V(ix + 1, iy),
                Edge::H(ix, iy + 1),
                Edge::V(ix, iy),
            ];
            let crossed: Vec<usize> = (0..4).filter(|&k| above[k] != above[(k + 1) % 4]).collect();
            match crossed.len() {
                2 => segments.push((edges[crossed[0]], edges[crossed[1]])),
                4 => {
                    // Saddle: corners 0 and 2 on one side, 1 and 3 on the other.
                    let centre_above = (c[0] + c[1] + c[2] + c[3]) / 4.0 >= level;
                    if centre_above == above[0] {
                        // Corners 0 and 2 connected: cut off corners 1 and 3.
                        segments.push((edges[0], edges[1]));
                        segments.push((edges[2], edges[3]));
                    } else {
                        // Cut off corners 0 and 2.
                        segments.push((edges[3], edges[0]));
                        segments.push((edges[1], edges[2]));
                    }
                }
                _ => {}
            }
        }
    }

    // Chain the segments through their shared edges.
    let mut at: HashMap<Edge, Vec<usize>> = HashMap::new();
    for (i, (a, b)) in segments.iter().enumerate() {
        at.entry(*a).or_default().push(i);
        at.entry(*b).or_default().push(i);
    }
    let mut used = vec![false; segments.len()];
    // Open chains start at an edge with one segment; then the closed loops.
    let mut starts: Vec<(usize, Edge)> = Vec::new();
    for (i, (a, b)) in segments.iter().enumerate() {
        for e in [a, b] {
            if at[e].len() == 1 {
                starts.push((i, *e));
            }
        }
    }
    starts.extend(segments.iter().enumerate().map(|(i, (a, _))| (i, *a)));
    let mut lines = Vec::new();
    for (first, from) in starts {
        if used[first] {
            continue;
        }
        used[first] = true;
        let (a, b) = segments[first];
        let mut cur = if a == from { b } else { a };
        let mut line = vec![point(from), point(cur)];
        while let Some(&next) = at[&cur].iter().find(|&&s| !used[s]) {
            used[next] = true;
            let (a, b) = segments[next];
            cur = if a == cur { b } else { a };
            line.push(point(cur));
        }
        lines.push(line);
    }
    lines
}

/// A vertex of a cell polygon: position (axis coordinates) and value.
type Vertex = (f64, f64, f64);

/// Clip a convex polygon to `keep(z)`, where the boundary is `z = level` (Sutherland-Hodgman;
/// the crossing on each edge is linear interpolation, as in [`isolines`]).
fn clip(poly: &[Vertex], level: f64, above: bool) -> Vec<Vertex> {
    let inside = |v: &Vertex| if above { v.2 >= level } else { v.2 <= level };
    let mut out = Vec::with_capacity(poly.len() + 2);
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (ip, iq) = (inside(&p), inside(&q));
        if ip {
            out.push(p);
        }
        if ip != iq {
            let t = ((level - p.2) / (q.2 - p.2)).clamp(0.0, 1.0);
            out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1), level));
        }
    }
    out
}

/// The filled regions of every band of one grid: for band `i` (between `levels[i-1]` and
/// `levels[i]`, open-ended below the first and above the last level) the polygons, in the
/// coordinates `x`, `y` (already in axis space: log10 for a log axis). `levels` must be sorted.
/// Cells with a NaN corner are skipped.
pub(crate) fn band_polygons(
    x: &[f64],
    y: &[f64],
    z: &[Vec<f64>],
    levels: &[f64],
) -> Vec<Vec<Vec<(f64, f64)>>> {
    let nb = levels.len() + 1;
    let mut bands: Vec<Vec<Vec<(f64, f64)>>> = vec![Vec::new(); nb];
    let value = |ix: usize, iy: usize| -> f64 {
        z.get(iy)
            .and_then(|row| row.get(ix))
            .copied()
            .unwrap_or(f64::NAN)
    };
    if x.len() < 2 || y.len() < 2 {
        return bands;
    }
    // Band of a value: the number of levels <= it.
    let band_of = |v: f64| levels.partition_point(|&l| l <= v);
    for iy in 0..y.len() - 1 {
        for ix in 0..x.len() - 1 {
            let quad: [Vertex; 4] = [
                (x[ix], y[iy], value(ix, iy)),
                (x[ix + 1], y[iy], value(ix + 1, iy)),
                (x[ix + 1], y[iy + 1], value(ix + 1, iy + 1)),
                (x[ix], y[iy + 1], value(ix, iy + 1)),
            ];
            if quad.iter().any(|v| !v.2.is_finite()) {
                continue;
            }
            let zs = quad.map(|v| v.2);
            let zmin = zs.iter().copied().fold(f64::INFINITY, f64::min);
            let zmax = zs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let (b0, b1) = (band_of(zmin), band_of(zmax));
            if b0 == b1 {
                bands[b0].push(quad.iter().map(|v| (v.0, v.1)).collect());
                continue;
            }
            // A saddle for some level: split into four triangles about the centre.
            let (d02_lo, d02_hi) = (zs[0].min(zs[2]), zs[0].max(zs[2]));
            let (d13_lo, d13_hi) = (zs[1].min(zs[3]), zs[1].max(zs[3]));
            let saddle = levels
                .iter()
                .any(|&l| (l > d13_hi && l <= d02_lo) || (l > d02_hi && l <= d13_lo));
            let pieces: Vec<Vec<Vertex>> = if saddle {
                let centre = (
                    0.5 * (x[ix] + x[ix + 1]),
                    0.5 * (y[iy] + y[iy + 1]),
                    zs.iter().sum::<f64>() / 4.0,
                );
                (0..4)
                    .map(|k| vec![quad[k], quad[(k + 1) % 4], centre])
                    .collect()
            } else {
                vec![quad.to_vec()]
            };
            for piece in &pieces {
                for (b, band) in bands.iter_mut().enumerate().take(b1 + 1).skip(b0) {
                    let mut poly = piece.clone();
                    if b > 0 {
                        poly = clip(&poly, levels[b - 1], true);
                    }
                    if b < levels.len() && poly.len() >= 3 {
                        poly = clip(&poly, levels[b], false);
                    }
                    if poly.len() >= 3 {
                        band.push(poly.iter().map(|v| (v.0, v.1)).collect());
                    }
                }
            }
        }
    }
    bands
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .collect()
    }

    fn field(x: &[f64], y: &[f64], f: impl Fn(f64, f64) -> f64) -> Vec<Vec<f64>> {
        y.iter()
            .map(|&yy| x.iter().map(|&xx| f(xx, yy)).collect())
            .collect()
    }

    /// z = x + 2y is linear, so linear interpolation along the edges is exact: every point
    /// satisfies x + 2y = level up to rounding (1e-12 on values of order 1).
    #[test]
    fn linear_field_gives_exact_straight_lines() {
        let (x, y) = (grid(20, 0.0, 1.0), grid(15, -0.5, 1.0));
        let z = field(&x, &y, |x, y| x + 2.0 * y);
        for level in [-0.3, 0.0, 0.77, 1.5, 2.2] {
            let lines = isolines(&x, &y, &z, level);
            assert_eq!(
                lines.len(),
                1,
                "level {level}: one open line across the grid"
            );
            assert!(lines[0].len() > 5);
            for &(px, py) in &lines[0] {
                assert!(
                    (px + 2.0 * py - level).abs() < 1e-12,
                    "({px}, {py}) off the line x + 2y = {level}"
                );
                assert!((0.0..=1.0).contains(&px) && (-0.5..=1.0).contains(&py));
            }
        }
    }

    /// z = x^2 + y^2 on a grid of spacing h. Every returned point is an edge crossing. Along an
    /// axis-parallel edge f'' = 2, and linear interpolation of a function errs by at most
    /// h^2/8 * max|f''| = h^2/4 (at the edge's midpoint); for this convex f the interpolant lies
    /// above f, so at a crossing r^2 - h^2/4 <= |p|^2 <= r^2 (r = sqrt(level)), i.e. the point is
    /// within r - sqrt(r^2 - h^2/4) (~ h^2/(8r): the value error over |grad f| = 2r) inside the
    /// circle. The lines are closed loops.
    #[test]
    fn quadratic_field_lies_on_circles_within_the_interpolation_bound() {
        let n = 40;
        let (x, y) = (grid(n, -1.0, 1.0), grid(n, -1.0, 1.0));
        let h = 2.0 / n as f64;
        let z = field(&x, &y, |x, y| x * x + y * y);
        for level in [0.09, 0.25, 0.5, 0.81] {
            let r: f64 = f64::sqrt(level);
            let bound = r - (r * r - h * h / 4.0).sqrt();
            let lines = isolines(&x, &y, &z, level);
            assert_eq!(lines.len(), 1, "level {level}: one closed loop");
            let line = &lines[0];
            assert_eq!(line.first(), line.last(), "closed");
            let mut worst: f64 = 0.0;
            for &(px, py) in line {
                let d = (px * px + py * py).sqrt() - r;
                assert!(
                    d <= 1e-15,
                    "level {level}: ({px}, {py}) outside the circle by {d}"
                );
                worst = worst.max(-d);
            }
            assert!(
                worst <= bound * (1.0 + 1e-9),
                "level {level}: {worst} > {bound}"
            );
            assert!(
                worst > 0.1 * bound,
                "the bound is not vacuous: {worst} vs {bound}"
            );
            // It goes all the way round: the points span every quadrant.
            assert!(line.iter().any(|p| p.0 > 0.9 * r) && line.iter().any(|p| p.0 < -0.9 * r));
            assert!(line.iter().any(|p| p.1 > 0.9 * r) && line.iter().any(|p| p.1 < -0.9 * r));
        }
    }

    #[test]
    fn levels_outside_the_range_give_nothing() {
        let (x, y) = (grid(5, 0.0, 1.0), grid(5, 0.0, 1.0));
        let z = field(&x, &y, |x, y| x + y);
        assert!(isolines(&x, &y, &z, -0.1).is_empty());
        assert!(isolines(&x, &y, &z, 2.1).is_empty());
        assert!(isolines(&x, &y, &z, f64::NAN).is_empty());
        assert!(isolines(&x[..1], &y, &z, 1.0).is_empty());
    }

    /// A NaN node removes the four cells around it: no segment runs through them (every
    /// segment lies in one cell, so its midpoint is inside that cell or on its boundary).
    #[test]
    fn nan_cells_get_no_segments() {
        let (x, y) = (grid(10, 0.0, 1.0), grid(10, 0.0, 1.0));
        let mut z = field(&x, &y, |x, y| x + 2.0 * y);
        z[5][4] = f64::NAN; // at (0.4, 0.5): the hole is (0.3, 0.5) x (0.4, 0.6)
        let level = 0.4 + 2.0 * 0.5;
        let lines = isolines(&x, &y, &z, level);
        assert!(lines.len() >= 2, "the line is cut in two by the hole");
        let mut n = 0;
        for line in &lines {
            for w in line.windows(2) {
                let (mx, my) = (0.5 * (w[0].0 + w[1].0), 0.5 * (w[0].1 + w[1].1));
                let inside =
                    mx > 0.3 + 1e-9 && mx < 0.5 - 1e-9 && my > 0.4 + 1e-9 && my < 0.6 - 1e-9;
                assert!(!inside, "segment through the NaN cells at ({mx}, {my})");
                n += 1;
            }
        }
        assert!(n >= 10);
        // Without the NaN the same level runs straight through that region.
        let z = field(&x, &y, |x, y| x + 2.0 * y);
        let through = isolines(&x, &y, &z, level)
            .iter()
            .flatten()
            .any(|p| p.0 > 0.3 && p.0 < 0.5 && p.1 > 0.4 && p.1 < 0.6);
        assert!(through);
    }

    /// A saddle cell: the mean decides which corners connect.
    #[test]
    fn saddles_follow_the_cell_mean() {
        let (x, y) = (vec![0.0, 1.0], vec![0.0, 1.0]);
        // Corners 0 and 2 high (1.0), 1 and 3 low (0.0); level 0.4 < mean 0.5: high corners
        // connect, the lines cut off the low corners 1 (bottom right) and 3 (top left).
        let z = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let lines = isolines(&x, &y, &z, 0.4);
        assert_eq!(lines.len(), 2);
        for l in &lines {
            let (mx, my) = (0.5 * (l[0].0 + l[1].0), 0.5 * (l[0].1 + l[1].1));
            assert!((mx > 0.5) != (my > 0.5), "{l:?} cuts off a low corner");
        }
        let lines = isolines(&x, &y, &z, 0.6);
        for l in &lines {
            let (mx, my) = (0.5 * (l[0].0 + l[1].0), 0.5 * (l[0].1 + l[1].1));
            assert!((mx > 0.5) == (my > 0.5), "{l:?} cuts off a high corner");
        }
    }

    /// The bands tile every valid cell: their areas add up to the grid's, less the NaN cells.
    #[test]
    fn bands_tile_the_valid_cells() {
        let area = |p: &Vec<(f64, f64)>| {
            let mut a = 0.0;
            for i in 0..p.len() {
                let (q, r) = (p[i], p[(i + 1) % p.len()]);
                a += q.0 * r.1 - r.0 * q.1;
            }
            0.5 * a
        };
        let (x, y) = (grid(12, -1.0, 1.0), grid(9, -1.0, 1.0));
        let mut z = field(&x, &y, |x, y| x * x - y * y + 0.3 * x);
        let levels = [-0.6, -0.2, 0.0, 0.2, 0.6];
        let total: f64 = band_polygons(&x, &y, &z, &levels)
            .iter()
            .flatten()
            .map(area)
            .sum();
        assert!((total - 4.0).abs() < 1e-12, "{total}");
        z[0][0] = f64::NAN; // one corner cell goes
        let cell = (2.0 / 12.0) * (2.0 / 9.0);
        let bands = band_polygons(&x, &y, &z, &levels);
        let total: f64 = bands.iter().flatten().map(area).sum();
        assert!((total - (4.0 - cell)).abs() < 1e-12, "{total}");
        assert!(
            bands.iter().all(|b| !b.is_empty()),
            "every band has a region"
        );
    }
}
