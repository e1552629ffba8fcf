//! The storyboard: one SVG with a panel per motion of a plan, in the fixed oblique view of
//! [`Projection`]. In each panel the object is drawn solid at the motion's first instant (only the
//! faces turned to the viewer, so hidden faces never show), up to a dozen later instants and the end
//! pose as ghosted outlines; fingers are coloured by mode (a finger on a face turned away is a dashed
//! ring), force fingers carry an arrow proportional to the commanded normal force with its value;
//! support contacts show sticking or sliding; the motion's direction or turning edge is marked. Labels
//! are placed where they overlap nothing already drawn and stay inside their panel. Under each panel:
//! the motion (numbered from 0, as in the plan file), the steps, the stability range against the
//! required one, the modes along the motion (one colour strip per instant) and the mode switches.
//! Panels wrap three to a row.

use std::fmt::Write;

use nalgebra::Vector3;

use super::colour::{
    FAIL, FORCE, MOTION, NONE, NOT_EXECUTING, POSITION, SLIDING, STICKING, mode_colour,
};
use super::projection::Projection;
use super::view::{View, ViewStep};
use crate::io::xml_text;
use crate::modes::Mode;
use crate::numeric::human;

const COLUMNS: usize = 3;
const PANEL_W: f64 = 330.0;
const DRAW_H: f64 = 250.0;
const TEXT_H: f64 = 100.0;
const MARGIN: f64 = 16.0;
const HEADER_H: f64 = 92.0;
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";
/// Later instants drawn as outlines per panel, at most (evenly spread over the motion).
const MAX_GHOSTS: usize = 12;
/// A later pose of an object with more hull faces than this is drawn as its outline only, and its
/// solid pose without the seams between faces (its outline drawn once).
const MAX_GHOST_FACES: usize = 64;
/// Panels drawn at most: a plan of more motions shows its first `MAX_PANELS - 1` and its last, and
/// says so (the viewer shows every step).
const MAX_PANELS: usize = 60;
/// Width (px) of one character of the 11 px labels, a little more than DejaVu Sans needs.
const CHAR_W: f64 = 6.6;

/// The storyboard of `view` as an SVG document.
pub fn storyboard(view: &View) -> String {
    let mut motions = group_motions(&view.steps);
    let all = motions.len();
    if all > MAX_PANELS {
        let last = motions[all - 1].clone();
        motions.truncate(MAX_PANELS - 1);
        motions.push(last);
    }
    let note_h = if all > MAX_PANELS { 24.0 } else { 0.0 };
    // At least two panels wide, so that the title, the legend and a lone panel fit.
    let columns = motions.len().clamp(2, COLUMNS);
    let rows = motions.len().div_ceil(COLUMNS).max(1);
    let width = MARGIN * 2.0 + PANEL_W * columns as f64;
    let height = HEADER_H + rows as f64 * (DRAW_H + TEXT_H) + MARGIN + note_h;
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="{FONT}" font-size="12">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    header(&mut svg, view, width);
    if motions.is_empty() {
        let _ = writeln!(
            svg,
            r#"<text x="{MARGIN}" y="{:.0}" fill="{}">This plan has no steps: no plan was found, so there is nothing to draw.</text>"#,
            HEADER_H + 24.0,
            FAIL.hex()
        );
    }
    for (k, range) in motions.iter().enumerate() {
        let x = MARGIN + (k % COLUMNS) as f64 * PANEL_W;
        let y = HEADER_H + (k / COLUMNS) as f64 * (DRAW_H + TEXT_H);
        panel(&mut svg, view, range.clone(), x, y);
    }
    if all > MAX_PANELS {
        let _ = writeln!(
            svg,
            r#"<text x="{MARGIN}" y="{:.0}" fill="{}">{all} motions: the first {} and the last are drawn; the viewer (-o plan.html) shows every step.</text>"#,
            height - MARGIN,
            FAIL.hex(),
            MAX_PANELS - 1
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// Consecutive steps of one motion.
fn group_motions(steps: &[ViewStep]) -> Vec<std::ops::Range<usize>> {
    let mut out: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, s) in steps.iter().enumerate() {
        match out.last_mut() {
            Some(r) if steps[r.start].motion == s.motion => r.end = i + 1,
            _ => out.push(i..i + 1),
        }
    }
    out
}

fn header(svg: &mut String, view: &View, width: f64) {
    let status = if view.found { "plan found" } else { "no plan" };
    let _ = writeln!(
        svg,
        r#"<text x="{MARGIN}" y="24" font-size="17" font-weight="bold">{}</text>"#,
        xml_text(&view.task)
    );
    let _ = writeln!(
        svg,
        r#"<text x="{MARGIN}" y="43" fill="{}">{status} · {} steps · cost {} · {} mode switches · required stability {}</text>"#,
        if view.found {
            "#445".to_string()
        } else {
            FAIL.hex()
        },
        view.steps.len(),
        view.cost.map_or("-".to_string(), |c| format!("{c:.3}")),
        view.mode_switches,
        view.min_stability
    );
    let mut items = vec![
        (POSITION, "position finger"),
        (FORCE, "force finger, arrow = commanded force"),
        (NONE, "no admissible modes"),
        (STICKING, "sticking support"),
        (SLIDING, "sliding support"),
        (MOTION, "motion / turning edge"),
    ];
    if view.steps.iter().any(|s| s.executes == Some(false)) {
        items.push((NOT_EXECUTING, "bar: not executable in the execution model"));
    }
    // Legend entries left to right, wrapping onto a second line on a narrow board.
    let (mut x, mut y) = (MARGIN, 58.0);
    for (c, label) in items {
        let w = 22.0 + 6.2 * label.len() as f64;
        if x + w > width - MARGIN && x > MARGIN {
            (x, y) = (MARGIN, y + 16.0);
        }
        let _ = writeln!(
            svg,
            r#"<circle cx="{:.1}" cy="{y:.1}" r="5" fill="{}"/><text x="{:.1}" y="{:.1}" font-size="11">{label}</text>"#,
            x + 5.0,
            c.hex(),
            x + 14.0,
            y + 4.0
        );
        x += w;
    }
}

/// Outward normal of a face (Newell's method), world frame.
fn outward(points: &[Vector3<f64>]) -> Vector3<f64> {
    let mut n = Vector3::zeros();
    for i in 0..points.len() {
        let (a, b) = (points[i], points[(i + 1) % points.len()]);
        n += Vector3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    n.try_normalize(1e-15).unwrap_or_else(Vector3::z)
}

fn path(points: &[(f64, f64)], close: bool) -> String {
    let mut d = String::new();
    for (i, (x, y)) in points.iter().enumerate() {
        let _ = write!(d, "{}{x:.1},{y:.1}", if i == 0 { "M" } else { " L" });
    }
    if close {
        d.push_str(" Z");
    }
    d
}

/// Boxes (px) already taken in a panel, and the panel's drawing area: labels go where they overlap
/// neither, or are left out. The boxes are filed in a grid of [`CELL`]-px cells over the area, so
/// a label checks only the boxes near it: placing labels is linear in the marks, not quadratic.
struct Labels {
    area: (f64, f64, f64, f64),
    boxes: Vec<(f64, f64, f64, f64)>,
    columns: usize,
    rows: usize,
    /// Per cell (row-major), the boxes overlapping it.
    cells: Vec<Vec<u32>>,
}

/// Labels a panel tries to place (force values, then finger names): far more than fit legibly, so
/// a plan with thousands of fingers draws them all but labels only the first.
const MAX_LABEL_TRIES: usize = 200;

/// Side of a label grid cell (px).
const CELL: f64 = 24.0;

impl Labels {
    fn new(x: f64, y: f64, w: f64, h: f64) -> Labels {
        let columns = (w / CELL).ceil().max(1.0) as usize;
        let rows = (h / CELL).ceil().max(1.0) as usize;
        Labels {
            area: (x, y, x + w, y + h),
            boxes: Vec::new(),
            columns,
            rows,
            cells: vec![Vec::new(); columns * rows],
        }
    }

    /// The cells a box overlaps (column and row ranges), or `None` when it lies outside the area
    /// (where no label goes).
    fn cells_of(
        &self,
        b: (f64, f64, f64, f64),
    ) -> Option<(
        std::ops::RangeInclusive<usize>,
        std::ops::RangeInclusive<usize>,
    )> {
        let a = self.area;
        // Not NaN and overlapping the area (boxes that only touch it overlap no label).
        if !(b.2 > a.0 && b.0 < a.2 && b.3 > a.1 && b.1 < a.3) {
            return None;
        }
        let index =
            |v: f64, lo: f64, n: usize| (((v - lo) / CELL).floor().max(0.0) as usize).min(n - 1);
        Some((
            index(b.0, a.0, self.columns)..=index(b.2, a.0, self.columns),
            index(b.1, a.1, self.rows)..=index(b.3, a.1, self.rows),
        ))
    }

    fn push(&mut self, b: (f64, f64, f64, f64)) {
        if let Some((columns, rows)) = self.cells_of(b) {
            let k = self.boxes.len() as u32;
            for r in rows {
                for c in columns.clone() {
                    self.cells[r * self.columns + c].push(k);
                }
            }
            self.boxes.push(b);
        }
    }

    /// Mark a box (centre, half sizes) as taken.
    fn take(&mut self, (cx, cy): (f64, f64), hw: f64, hh: f64) {
        self.push((cx - hw, cy - hh, cx + hw, cy + hh));
    }

    /// Mark the boxes along a line (an arrow) as taken.
    fn take_line(&mut self, a: (f64, f64), b: (f64, f64)) {
        let n = (((b.0 - a.0).hypot(b.1 - a.1)) / 6.0)
            .ceil()
            .clamp(1.0, 10_000.0) as usize;
        for i in 0..=n {
            let t = i as f64 / n as f64;
            self.take((a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t), 3.0, 3.0);
        }
    }

    /// Whether `b` (inside the area) overlaps no taken box.
    fn free(&self, b: (f64, f64, f64, f64)) -> bool {
        let Some((columns, rows)) = self.cells_of(b) else {
            return true;
        };
        rows.into_iter().all(|r| {
            columns.clone().all(|c| {
                self.cells[r * self.columns + c].iter().all(|&k| {
                    let t = self.boxes[k as usize];
                    b.2 <= t.0 || t.2 <= b.0 || b.3 <= t.1 || t.3 <= b.1
                })
            })
        })
    }

    /// Where a `text` of `size` px fits near `at`: the top-left of the first free spot (above,
    /// below, right, left, then farther out), which is taken.
    fn place(&mut self, at: (f64, f64), text: &str, size: f64) -> Option<(f64, f64)> {
        let w = CHAR_W * size / 11.0 * text.chars().count() as f64;
        let h = size + 1.0;
        let offsets = [(0.0, -1.0), (0.0, 1.0), (1.0, 0.0), (-1.0, 0.0)];
        for ring in [8.0, 18.0, 30.0] {
            for (dx, dy) in offsets {
                let x0 = at.0 + dx * ring - w / 2.0 + dx * w / 2.0;
                let y0 = at.1 + dy * ring - h / 2.0 + dy * h / 2.0;
                let b = (x0, y0, x0 + w, y0 + h);
                let inside = b.0 >= self.area.0
                    && b.1 >= self.area.1
                    && b.2 <= self.area.2
                    && b.3 <= self.area.3;
                if inside && self.free(b) {
                    self.push(b);
                    return Some((x0, y0));
                }
            }
        }
        None
    }
}

/// Force arrows are this many object sizes long at the force limit (as in the viewer).
const ARROW_AT_LIMIT: f64 = 0.6;

/// Where a force finger's arrow starts (world): `len` before the contact along the inward normal.
fn arrow_tail(view: &View, s: &ViewStep, k: usize) -> Option<Vector3<f64>> {
    let f = &s.fingers[k];
    let force = f.force.filter(|_| f.mode == Some(Mode::Force))?;
    let len = (ARROW_AT_LIMIT * view.size * force / view.max_normal_force).max(0.08 * view.size);
    Some(s.world(&f.point) - s.world_dir(&f.normal) * len)
}

fn panel(svg: &mut String, view: &View, range: std::ops::Range<usize>, x: f64, y: f64) {
    let steps = &view.steps[range.clone()];
    let first = &steps[0];
    // The poses drawn: the first instant, up to MAX_GHOSTS later ones, and the end pose (the next
    // step).
    let later = steps.len() - 1;
    let stride = later.div_ceil(MAX_GHOSTS).max(1);
    let mut poses: Vec<&ViewStep> = steps.iter().step_by(stride).collect();
    if stride > 1 && later % stride != 0 {
        poses.push(&steps[later]);
    }
    if let Some(end) = view.steps.get(range.end) {
        poses.push(end);
    }
    let world: Vec<Vec<Vector3<f64>>> = poses
        .iter()
        .map(|s| view.vertices.iter().map(|v| s.world(v)).collect())
        .collect();
    // The table patch under every pose, a little wider than the object.
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for v in world.iter().flatten() {
        lo = (lo.0.min(v.x), lo.1.min(v.y));
        hi = (hi.0.max(v.x), hi.1.max(v.y));
    }
    let pad = 0.25 * view.size;
    let table = [
        Vector3::new(lo.0 - pad, lo.1 - pad, 0.0),
        Vector3::new(hi.0 + pad, lo.1 - pad, 0.0),
        Vector3::new(hi.0 + pad, hi.1 + pad, 0.0),
        Vector3::new(lo.0 - pad, hi.1 + pad, 0.0),
    ];
    // Fit every pose, the table and the force arrows of the solid instant.
    let mut extent: Vec<Vector3<f64>> = world.iter().flatten().copied().collect();
    extent.extend(table);
    extent.extend((0..first.fingers.len()).filter_map(|k| arrow_tail(view, first, k)));
    let frame = (x + 24.0, y + 22.0, PANEL_W - 48.0, DRAW_H - 60.0);
    let proj = Projection::fit(&extent, frame);
    let failing = steps.iter().any(|s| !s.meets);
    let _ = writeln!(
        svg,
        r#"<g><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" rx="6" fill="none" stroke="{}" stroke-width="{}"/>"#,
        x + 4.0,
        y + 2.0,
        PANEL_W - 8.0,
        DRAW_H + TEXT_H - 8.0,
        if failing {
            FAIL.hex()
        } else {
            "#d5dae0".to_string()
        },
        if failing { 2 } else { 1 }
    );
    let t: Vec<(f64, f64)> = table.iter().map(|p| proj.screen(p)).collect();
    let _ = writeln!(
        svg,
        r##"<path d="{}" fill="#eef1f4" stroke="#b9c2cc"/>"##,
        path(&t, true)
    );
    scale_bar(svg, &proj, x + 14.0, y + DRAW_H - 20.0);
    // Ghosts: later instants and the end pose, outlines of their visible faces.
    for (k, w) in world.iter().enumerate().skip(1) {
        let last = k + 1 == world.len();
        faces(
            svg,
            view,
            &proj,
            poses[k],
            w,
            false,
            if last { 0.55 } else { 0.25 },
            last,
        );
    }
    faces(svg, view, &proj, first, &world[0], true, 1.0, false);
    let mut labels = Labels::new(x + 8.0, y + 6.0, PANEL_W - 16.0, DRAW_H - 30.0);
    marks(svg, view, &proj, first, &mut labels);
    caption(svg, view, steps, x, y + DRAW_H);
    svg.push_str("</g>\n");
}

/// The visible faces of the object at one pose: filled and shaded when `solid`, else outlines at
/// `opacity` (dashed for the end pose). A non-convex object, solid: first its concave triangles
/// that face the viewer, farthest first (they lie inside the hull, so behind every visible hull
/// face), then the hull faces that are only partly real surface (a faint, nearly clear fill with
/// dashed outlines, their real triangles shaded), then the faces that are all real surface.
#[allow(clippy::too_many_arguments)]
fn faces(
    svg: &mut String,
    view: &View,
    proj: &Projection,
    step: &ViewStep,
    world: &[Vector3<f64>],
    solid: bool,
    opacity: f64,
    dashed: bool,
) {
    let light = Vector3::new(0.3, -0.5, 0.8).normalize();
    let fine = view.faces.len() > MAX_GHOST_FACES;
    if !solid {
        // Outlines of the visible faces; of a finely tessellated object, its outline only.
        let outlines: Vec<ScreenPolygon> = if fine {
            vec![outline(world.iter().map(|p| proj.screen(p)).collect())]
        } else {
            let visible = visible_faces(&view.faces, proj, world);
            visible.into_iter().map(|(_, _, screen)| screen).collect()
        };
        let dash = if dashed {
            r#" stroke-dasharray="4 3""#
        } else {
            ""
        };
        for screen in &outlines {
            let _ = writeln!(
                svg,
                r##"<path d="{}" fill="none" stroke="#55606e" stroke-opacity="{opacity}" stroke-width="1"{dash}/>"##,
                path(screen, true)
            );
        }
        return;
    }
    let mut visible = visible_faces(&view.faces, proj, world);
    // A shaded triangle (object frame) with its seams hidden by a stroke of its own fill.
    let triangle = |svg: &mut String, t: &[[f64; 3]; 3], n: &Vector3<f64>| {
        let fill = face_fill(n, &light);
        let pts: Vec<(f64, f64)> = t.iter().map(|p| proj.screen(&step.world(p))).collect();
        let _ = writeln!(
            svg,
            r##"<path d="{}" fill="{fill}" stroke="{fill}" stroke-width="0.6" stroke-linejoin="round"/>"##,
            path(&pts, true)
        );
    };
    let mut inside: Vec<(f64, usize, Vector3<f64>)> = view
        .concave
        .iter()
        .enumerate()
        .filter_map(|(k, t)| {
            let w: Vec<Vector3<f64>> = t.iter().map(|p| step.world(p)).collect();
            let n = (w[1] - w[0]).cross(&(w[2] - w[0])).try_normalize(0.0)?;
            let depth = (w[0] + w[1] + w[2]).dot(&proj.toward_viewer);
            proj.faces_viewer(&n).then_some((depth, k, n))
        })
        .collect();
    inside.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    for (_, k, n) in &inside {
        triangle(svg, &view.concave[*k], n);
    }
    let partial = |i: usize| view.material.get(i).is_some_and(Option::is_some);
    visible.sort_by_key(|&(i, _, _)| !partial(i));
    for (i, n, screen) in &visible {
        let d = path(screen, true);
        if partial(*i) {
            let _ = writeln!(
                svg,
                r##"<path d="{d}" fill="#e8ecf1" fill-opacity="0.15" stroke="#8a96a3" stroke-width="0.8" stroke-dasharray="2.5 2" stroke-linejoin="round"/>"##
            );
            for t in view.material[*i].iter().flatten() {
                triangle(svg, t, n);
            }
        } else if fine {
            // Many thin faces: seams hidden (the outline is drawn once below).
            let fill = face_fill(n, &light);
            let _ = writeln!(
                svg,
                r##"<path d="{d}" fill="{fill}" stroke="{fill}" stroke-width="0.6" stroke-linejoin="round"/>"##
            );
        } else {
            let _ = writeln!(
                svg,
                r##"<path d="{d}" fill="{}" stroke="#1d2733" stroke-width="1.2" stroke-linejoin="round"/>"##,
                face_fill(n, &light)
            );
        }
    }
    if fine {
        let screen = outline(world.iter().map(|p| proj.screen(p)).collect());
        let _ = writeln!(
            svg,
            r##"<path d="{}" fill="none" stroke="#1d2733" stroke-width="1.2" stroke-linejoin="round"/>"##,
            path(&screen, true)
        );
    }
}

/// Convex hull of screen points (monotone chain), counter-clockwise in (x, y): the outline of a
/// convex object's projection.
fn outline(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &q in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], q) <= 0.0 {
            lower.pop();
        }
        lower.push(q);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &q in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], q) <= 0.0 {
            upper.pop();
        }
        upper.push(q);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The shaded fill of a face with outward normal `n` (world) under `light`.
fn face_fill(n: &Vector3<f64>, light: &Vector3<f64>) -> String {
    let shade = 0.55 + 0.45 * n.dot(light).max(0.0);
    let c = |base: f64| (base * shade).round().clamp(0.0, 255.0) as u8;
    format!("#{:02x}{:02x}{:02x}", c(196.0), c(208.0), c(226.0))
}

/// A polygon on the panel (px).
type ScreenPolygon = Vec<(f64, f64)>;

/// The faces of a convex object (vertex indices into `world`, counter-clockwise from outside) that
/// face the viewer, with their outward normals and screen polygons. For a convex object these never
/// overlap, and together they cover its projected outline exactly: hidden faces never show.
fn visible_faces(
    faces: &[Vec<usize>],
    proj: &Projection,
    world: &[Vector3<f64>],
) -> Vec<(usize, Vector3<f64>, ScreenPolygon)> {
    faces
        .iter()
        .enumerate()
        .filter_map(|(i, f)| {
            let pts: Vec<Vector3<f64>> = f.iter().map(|&v| world[v]).collect();
            let n = outward(&pts);
            proj.faces_viewer(&n)
                .then(|| (i, n, pts.iter().map(|p| proj.screen(p)).collect()))
        })
        .collect()
}

/// Fingers, force arrows, supports and the motion's direction or edge at step `s`; then the labels
/// (force values first, finger names after) where `labels` finds room.
fn marks(svg: &mut String, view: &View, proj: &Projection, s: &ViewStep, labels: &mut Labels) {
    let r = 5.0;
    for c in &s.supports {
        let (px, py) = proj.screen(&s.world(&c.point));
        let colour = if c.sliding { SLIDING } else { STICKING };
        let _ = writeln!(
            svg,
            r#"<circle cx="{px:.1}" cy="{py:.1}" r="4" fill="{}" stroke="white" stroke-width="1"/>"#,
            colour.hex()
        );
        if let Some(v) = c.velocity {
            let tip = s.world(&c.point) + Vector3::from(v) * 0.2 * view.size;
            arrow(svg, (px, py), proj.screen(&tip), &SLIDING.hex(), 1.5);
        }
    }
    if let Some([a, b]) = s.edge {
        let (pa, pb) = (
            proj.screen(&s.world(&view.vertices[a])),
            proj.screen(&s.world(&view.vertices[b])),
        );
        let _ = writeln!(
            svg,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="4" stroke-linecap="round"/>"#,
            pa.0,
            pa.1,
            pb.0,
            pb.1,
            MOTION.hex()
        );
    }
    if let Some(v) = s.about {
        let (px, py) = proj.screen(&s.world(&view.vertices[v]));
        let _ = writeln!(
            svg,
            r#"<circle cx="{px:.1}" cy="{py:.1}" r="6" fill="{}"/>"#,
            MOTION.hex()
        );
    }
    if let Some(d) = s.direction {
        let c = Vector3::from(s.position);
        let from = proj.screen(&(c + Vector3::from(d) * 0.1 * view.size));
        let to = proj.screen(&(c + Vector3::from(d) * 0.75 * view.size));
        arrow(svg, from, to, &MOTION.hex(), 3.0);
        labels.take_line(from, to);
    }
    let mut texts: Vec<((f64, f64), String, Option<String>)> = Vec::new();
    if let (Some(centre), Some(turn)) = (s.center, s.turn_deg) {
        let pts: Vec<(f64, f64)> = turn_arc(centre, s.position, turn, 0.8 * view.size)
            .iter()
            .map(|p| proj.screen(p))
            .collect();
        let _ = writeln!(
            svg,
            r#"<path d="{}" fill="none" stroke="{}" stroke-width="2.5"/>"#,
            path(&pts, false),
            MOTION.hex()
        );
        arrow(
            svg,
            pts[pts.len() - 3],
            pts[pts.len() - 1],
            &MOTION.hex(),
            2.5,
        );
        texts.push((
            pts[pts.len() / 2],
            format!("{turn:+.1} deg"),
            Some(MOTION.hex()),
        ));
    }
    let mut names = Vec::new();
    for (k, f) in s.fingers.iter().enumerate() {
        let p = s.world(&f.point);
        let hidden = !proj.faces_viewer(&-s.world_dir(&f.normal));
        let (px, py) = proj.screen(&p);
        let colour = f.mode.map_or(NONE, mode_colour).hex();
        if let (Some(tail), Some(force)) = (arrow_tail(view, s, k), f.force) {
            let tail = proj.screen(&tail);
            arrow(svg, tail, (px, py), &FORCE.hex(), 2.5);
            labels.take_line(tail, (px, py));
            texts.push((tail, format!("{} N", human(force)), Some(FORCE.hex())));
        }
        // A finger on a face turned away is a dashed ring in its colour; a visible one a filled dot.
        let _ = if hidden {
            writeln!(
                svg,
                r#"<circle cx="{px:.1}" cy="{py:.1}" r="{r}" fill="white" fill-opacity="0.6" stroke="{colour}" stroke-width="2.5" stroke-dasharray="3 2"/>"#
            )
        } else {
            writeln!(
                svg,
                r#"<circle cx="{px:.1}" cy="{py:.1}" r="{r}" fill="{colour}" stroke="white" stroke-width="1.5"/>"#
            )
        };
        labels.take((px, py), r + 1.0, r + 1.0);
        names.push(((px, py), format!("f{k}"), None));
    }
    for (at, text, colour) in texts.into_iter().chain(names).take(MAX_LABEL_TRIES) {
        let size = if colour.is_some() { 11.0 } else { 10.0 };
        if let Some((tx, ty)) = labels.place(at, &text, size) {
            let _ = writeln!(
                svg,
                r##"<text x="{tx:.1}" y="{:.1}" font-size="{size}" fill="{}" stroke="white" stroke-width="3" paint-order="stroke">{}</text>"##,
                ty + size - 1.0,
                colour.as_deref().unwrap_or("#223"),
                xml_text(&text)
            );
        }
    }
}

/// Points (world, on the table) of an arc about `centre` through `turn_deg`, starting on the side of
/// the centre of mass (or along +x when it sits on the axis), `radius` beyond it.
fn turn_arc(centre: [f64; 2], com: [f64; 3], turn_deg: f64, radius: f64) -> Vec<Vector3<f64>> {
    let (dx, dy) = (com[0] - centre[0], com[1] - centre[1]);
    let start = if dx.hypot(dy) > 1e-9 {
        dy.atan2(dx)
    } else {
        0.0
    };
    let r = dx.hypot(dy) + radius;
    (0..=24)
        .map(|i| {
            let a = start + turn_deg.to_radians() * f64::from(i) / 24.0;
            Vector3::new(centre[0] + r * a.cos(), centre[1] + r * a.sin(), 0.0)
        })
        .collect()
}

fn arrow(svg: &mut String, from: (f64, f64), to: (f64, f64), colour: &str, width: f64) {
    let (dx, dy) = (to.0 - from.0, to.1 - from.1);
    let len = (dx * dx + dy * dy).sqrt();
    if len < 1e-6 {
        return;
    }
    let (ux, uy) = (dx / len, dy / len);
    let head = (3.5 * width).min(0.6 * len);
    let base = (to.0 - ux * head, to.1 - uy * head);
    let side = (-uy * head * 0.5, ux * head * 0.5);
    let _ = writeln!(
        svg,
        r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{colour}" stroke-width="{width}"/><path d="M{:.1},{:.1} L{:.1},{:.1} L{:.1},{:.1} Z" fill="{colour}"/>"#,
        from.0,
        from.1,
        base.0,
        base.1,
        to.0,
        to.1,
        base.0 + side.0,
        base.1 + side.1,
        base.0 - side.0,
        base.1 - side.1
    );
}

/// A horizontal bar of a round length about 60 px long on this panel, with its length.
fn scale_bar(svg: &mut String, proj: &Projection, x: f64, y: f64) {
    // Pixels per metre along the world x axis, which is what the bar measures.
    let a = proj.screen(&Vector3::zeros());
    let b = proj.screen(&Vector3::new(1.0, 0.0, 0.0));
    let per_m = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2))
        .sqrt()
        .max(1e-12);
    let raw = 60.0 / per_m;
    let p10 = 10f64.powf(raw.log10().floor());
    let len = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p10)
        .rfind(|&l| l <= raw)
        .unwrap_or(p10);
    let px = len * per_m;
    let text = if len >= 1.0 {
        format!("{len} m along x")
    } else if len >= 0.01 {
        format!("{} cm along x", (len * 1000.0).round() / 10.0)
    } else {
        format!("{} mm along x", (len * 1e4).round() / 10.0)
    };
    let _ = writeln!(
        svg,
        r##"<line x1="{x:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#445" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="10" fill="#445">{text}</text>"##,
        x + px,
        x + px + 6.0,
        y + 4.0
    );
}

fn caption(svg: &mut String, view: &View, steps: &[ViewStep], x: f64, y: f64) {
    let first = &steps[0];
    let last = &steps[steps.len() - 1];
    let title = format!("motion {} · {}", first.motion, first.primitive);
    let range = if steps.len() == 1 {
        format!("step {}", first.index)
    } else {
        format!("steps {}–{}", first.index, last.index)
    };
    let values: Vec<f64> = steps.iter().filter_map(|s| s.stability).collect();
    let stab = match (
        values.iter().copied().reduce(f64::min),
        values.iter().copied().reduce(f64::max),
    ) {
        (Some(a), Some(b)) if values.len() == steps.len() && human(a) == human(b) => {
            format!(
                " · stability {} (required > {})",
                human(a),
                view.min_stability
            )
        }
        (Some(a), Some(b)) if values.len() == steps.len() => {
            format!(
                " · stability {}–{} (required > {})",
                human(a),
                human(b),
                view.min_stability
            )
        }
        _ => String::new(),
    };
    let lines = [
        (title, r#" font-weight="bold""#),
        (first.label.clone(), r#" font-size="11""#),
        (format!("{range}{stab}"), ""),
    ];
    for (k, (text, style)) in lines.iter().enumerate() {
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}"{style}>{}</text>"#,
            x + 14.0,
            y + 8.0 + 15.0 * k as f64,
            xml_text(text)
        );
    }
    // Modes along the motion: a strip per instant in its vector's colour, the letters of each new
    // vector over its first strip when they fit.
    let strip_w = (PANEL_W - 28.0) / steps.len() as f64;
    let cy = y + 46.0;
    let letters_w = |m: &str| CHAR_W * 10.0 / 11.0 * m.chars().count() as f64 + 4.0;
    let mut free_from = f64::NEG_INFINITY;
    for (i, s) in steps.iter().enumerate() {
        let cx = x + 14.0 + i as f64 * strip_w;
        let _ = writeln!(
            svg,
            r##"<rect x="{cx:.2}" y="{cy:.1}" width="{:.2}" height="14" fill="{}"/>"##,
            strip_w, s.colour
        );
        if s.executes == Some(false) {
            // Under the strip: the instant does not execute in the execution model.
            let _ = writeln!(
                svg,
                r##"<rect x="{cx:.2}" y="{:.1}" width="{:.2}" height="3" fill="{}"/>"##,
                cy + 15.0,
                strip_w,
                NOT_EXECUTING.hex()
            );
        }
        let new = i == 0 || steps[i - 1].modes != s.modes;
        if new && cx >= free_from && cx + letters_w(&s.modes) <= x + PANEL_W - 14.0 {
            let _ = writeln!(
                svg,
                r##"<text x="{:.1}" y="{:.1}" font-size="10" font-family="DejaVu Sans Mono, monospace">{}</text>"##,
                cx + 2.0,
                cy + 11.0,
                xml_text(&s.modes)
            );
            free_from = cx + letters_w(&s.modes);
        }
    }
    let switches: Vec<String> = steps
        .iter()
        .filter(|s| !s.switched.is_empty())
        .map(|s| {
            let who: Vec<String> = s.switched.iter().map(|k| format!("f{k}")).collect();
            format!("{} at step {}", who.join(" "), s.index)
        })
        .collect();
    let list = |v: &[String]| -> String {
        // At most four entries, then how many more: a caption line fits its panel.
        if v.len() <= 4 {
            v.join(", ")
        } else {
            format!("{} and {} more", v[..3].join(", "), v.len() - 3)
        }
    };
    let no_modes: Vec<String> = steps
        .iter()
        .filter(|s| s.stability.is_none())
        .map(|s| s.index.to_string())
        .collect();
    let below: Vec<String> = steps
        .iter()
        .filter(|s| s.stability.is_some() && !s.meets)
        .map(|s| s.index.to_string())
        .collect();
    let (text, colour) = if !no_modes.is_empty() {
        (
            format!(
                "fails: no admissible modes at step{} {}",
                if no_modes.len() == 1 { "" } else { "s" },
                list(&no_modes)
            ),
            FAIL.hex(),
        )
    } else if !below.is_empty() {
        (
            format!(
                "fails: below the required stability at step{} {}",
                if below.len() == 1 { "" } else { "s" },
                list(&below)
            ),
            FAIL.hex(),
        )
    } else if switches.is_empty() {
        (
            format!("modes {} · no mode switch", first.modes),
            "#334".to_string(),
        )
    } else {
        (
            format!("mode switches: {}", list(&switches)),
            "#334".to_string(),
        )
    };
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" fill="{colour}" font-size="{}">{}</text>"#,
        x + 14.0,
        cy + 30.0,
        if text.chars().count() > 50 { 10 } else { 12 },
        xml_text(&text)
    );
    let not_executing: Vec<String> = steps
        .iter()
        .filter(|s| s.executes == Some(false))
        .map(|s| s.index.to_string())
        .collect();
    if !not_executing.is_empty() {
        let text = format!(
            "not executable in the model: step{} {}",
            if not_executing.len() == 1 { "" } else { "s" },
            list(&not_executing)
        );
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" fill="{}" font-size="10">{}</text>"#,
            x + 14.0,
            cy + 44.0,
            NOT_EXECUTING.hex(),
            xml_text(&text)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn area(poly: &[(f64, f64)]) -> f64 {
        let n = poly.len();
        (0..n)
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % n]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum::<f64>()
            / 2.0
    }

    /// Hidden-face removal is exact: in any orientation the visible faces of a convex object (a box
    /// and a triangular prism, 200 random rotations each) tile its projected outline, so their areas
    /// add up to the outline's area (an overlap or a hole would break the sum).
    #[test]
    fn visible_faces_tile_the_outline_in_any_orientation() {
        let cube: Vec<Vector3<f64>> = (0..8)
            .map(|i| {
                Vector3::new(
                    f64::from(i & 1),
                    f64::from(i >> 1 & 1),
                    f64::from(i >> 2 & 1) * 0.5,
                )
            })
            .collect();
        let cube_faces = vec![
            vec![0, 2, 3, 1],
            vec![4, 5, 7, 6],
            vec![0, 1, 5, 4],
            vec![2, 6, 7, 3],
            vec![0, 4, 6, 2],
            vec![1, 3, 7, 5],
        ];
        let prism: Vec<Vector3<f64>> = vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.3, 0.8, 0.0),
            Vector3::new(0.0, 0.0, 2.0),
            Vector3::new(1.0, 0.0, 2.0),
            Vector3::new(0.3, 0.8, 2.0),
        ];
        let prism_faces = vec![
            vec![0, 2, 1],
            vec![3, 4, 5],
            vec![0, 1, 4, 3],
            vec![1, 2, 5, 4],
            vec![2, 0, 3, 5],
        ];
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for (vertices, faces) in [(cube, cube_faces), (prism, prism_faces)] {
            for _ in 0..200 {
                let axis = Vector3::new(next() - 0.5, next() - 0.5, next() - 0.5);
                let rot = UnitQuaternion::from_scaled_axis(axis.normalize() * next() * 6.3);
                let world: Vec<Vector3<f64>> = vertices.iter().map(|v| rot * v).collect();
                let proj = Projection::fit(&world, (0.0, 0.0, 100.0, 100.0));
                let visible = visible_faces(&faces, &proj, &world);
                // Screen y points down, so counter-clockwise faces have negative signed area.
                let sum: f64 = visible.iter().map(|(_, _, p)| -area(p)).sum();
                let outline = area(&super::outline(
                    world.iter().map(|p| proj.screen(p)).collect(),
                ));
                assert!(
                    visible.iter().all(|(_, _, p)| area(p) < 1e-9),
                    "a visible face is drawn back to front"
                );
                assert!(
                    (sum - outline).abs() < 1e-6 * outline.max(1.0),
                    "{sum} vs {outline}"
                );
            }
        }
    }
}
