//! Where each label of a lever goes: the plotting area, the names' rows under the lever, and the
//! speed numbers beside their dots, placed before anything is painted so that no label prints over
//! another, over a line, or out of its panel.

use bevy_egui::egui::{FontId, Pos2, Rect, Vec2};

use super::{Node, name_font, name_text, number_font, number_text, title_font};

/// Space kept between two labels, and between a label and the panel's edge (px).
pub(super) const LABEL_GAP_PX: f32 = 2.0;
/// Radius of a member's dot (px); numbers keep clear of every dot.
pub(super) const DOT_RADIUS_PX: f32 = 6.0;
/// Distance from a dot's centre to the corner of its number in the preferred places (px).
pub(super) const NUMBER_OFFSET_PX: f32 = 8.0;
/// Horizontal margin between the panel's edge and the outermost members (px).
pub(super) const SIDE_MARGIN_PX: f32 = 28.0;

/// Where everything of one lever goes inside its panel rect: computed before anything is
/// painted, from the text extents egui's fonts give, so that no label prints over another and
/// none leaves the panel.
#[derive(Debug, Clone)]
pub(super) struct LeverLayout {
    /// The plotting area: node positions and speeds map onto it.
    pub(super) inner: Rect,
    /// The title's box.
    pub(super) title: Rect,
    /// Each node's dot centre, in node order.
    pub(super) dots: Vec<Pos2>,
    /// Each node's name box, in node order (rows below the lever; see [`place_names`]).
    pub(super) names: Vec<Rect>,
    /// Each node's speed-number box, in node order (see [`place_numbers`]).
    pub(super) numbers: Vec<Rect>,
    /// Each member's vertical line as a box one pixel wide, in node order (numbers keep clear).
    pub(super) member_lines: Vec<Rect>,
    /// The torque arrows' boxes (numbers keep clear of them too).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) arrows: Vec<Rect>,
}

/// Half the width of the box a torque arrow's head needs (px).
pub(super) const ARROW_HALF_WIDTH_PX: f32 = 4.0;

/// Each member's vertical line, from the top to the bottom of the plotting area, as a box one
/// pixel wide.
pub(super) fn member_lines(dots: &[Pos2], inner: Rect) -> Vec<Rect> {
    dots.iter()
        .map(|p| {
            Rect::from_min_max(
                Pos2::new(p.x - 0.5, inner.top()),
                Pos2::new(p.x + 0.5, inner.bottom()),
            )
        })
        .collect()
}

/// An actuator's torque arrow from its dot, if it carries torque: it opposes the member's
/// rotation, 1 px per 4 N m, at most 60 px.
pub(super) fn torque_arrow(n: &Node) -> Option<Vec2> {
    let (_, torque) = n.actuator?;
    (torque.abs() > 0.5).then(|| {
        Vec2::new(
            0.0,
            (torque.abs() / 4.0).min(60.0) as f32 * n.speed.signum() as f32,
        )
    })
}

impl LeverLayout {
    /// Every text box: the title, the names and the numbers.
    #[cfg(test)]
    pub(super) fn text_boxes(&self) -> impl Iterator<Item = Rect> + '_ {
        std::iter::once(self.title)
            .chain(self.names.iter().copied())
            .chain(self.numbers.iter().copied())
    }
}

/// Whether two boxes come closer than [`LABEL_GAP_PX`] (exactly that far apart is clear: a number
/// at [`NUMBER_OFFSET_PX`] from its dot's centre keeps the gap to the dot and must fit there).
pub(super) fn collides(a: Rect, b: Rect) -> bool {
    let (a, b) = (a.expand(LABEL_GAP_PX / 2.0), b.expand(LABEL_GAP_PX / 2.0));
    a.min.x < b.max.x && b.min.x < a.max.x && a.min.y < b.max.y && b.min.y < a.max.y
}

/// `r` moved (not resized) so it lies inside `area` where it fits; a box wider or taller than
/// `area` is put at its left or top edge.
pub(super) fn clamp_into(r: Rect, area: Rect) -> Rect {
    let dx = if r.left() < area.left() {
        area.left() - r.left()
    } else if r.right() > area.right() {
        (area.right() - r.right()).max(area.left() - r.left())
    } else {
        0.0
    };
    let dy = if r.top() < area.top() {
        area.top() - r.top()
    } else if r.bottom() > area.bottom() {
        (area.bottom() - r.bottom()).max(area.top() - r.top())
    } else {
        0.0
    };
    r.translate(Vec2::new(dx, dy))
}

/// Greedy row placement of the names under a lever: in order of position, each name is centred
/// on its member's x (moved inside `area` at the edges) in the first row, counted from the top of
/// `area`, where it meets no name already placed. Members close on the lever's axis thus stagger
/// into rows; a leader line ties each name to its member. Returns the boxes in `xs`' order and
/// the number of rows used.
pub(super) fn place_names(xs: &[f32], sizes: &[Vec2], area: Rect) -> (Vec<Rect>, usize) {
    let row_h = sizes.iter().map(|s| s.y).fold(0.0, f32::max) + LABEL_GAP_PX;
    let mut order: Vec<usize> = (0..xs.len()).collect();
    order.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]));
    let mut placed: Vec<Option<Rect>> = vec![None; xs.len()];
    let mut rows = 0;
    for &i in &order {
        let mut row = 0;
        let rect = loop {
            let top = area.top() + row as f32 * row_h;
            let want = Rect::from_center_size(Pos2::new(xs[i], top + sizes[i].y / 2.0), sizes[i]);
            // inside the panel horizontally; the rows go down from `area`'s top
            let row_area = Rect::from_min_max(
                Pos2::new(area.left(), top),
                Pos2::new(area.right(), top + sizes[i].y),
            );
            let r = clamp_into(want, row_area);
            if !placed.iter().flatten().any(|p| collides(*p, r)) || row > xs.len() {
                break r;
            }
            row += 1;
        };
        rows = rows.max(row + 1);
        placed[i] = Some(rect);
    }
    (placed.into_iter().flatten().collect(), rows)
}

/// Greedy placement of the speed numbers beside their dots: in order of position, each number
/// takes the first of these places that stays inside `area` and meets no dot and no number
/// already placed: above right of its dot (the place a reader looks first), above left, below
/// right, below left, then the places of a grid (a line high, half a number wide) around them,
/// nearest the dot first. A number that
/// ends up away from its dot gets a leader line. `lines` are the boxes of what is drawn as a line
/// (each member's vertical line, the actuators' torque arrows), which a number keeps clear of too:
/// a line through a number hides its digits. Returns the boxes in `dots`' order.
pub(super) fn place_numbers(
    dots: &[Pos2],
    sizes: &[Vec2],
    lines: &[Rect],
    area: Rect,
) -> Vec<Rect> {
    let dot_box = |p: Pos2| Rect::from_center_size(p, Vec2::splat(2.0 * DOT_RADIUS_PX));
    let mut order: Vec<usize> = (0..dots.len()).collect();
    order.sort_by(|&a, &b| dots[a].x.total_cmp(&dots[b].x));
    let mut placed: Vec<Option<Rect>> = vec![None; dots.len()];
    for &i in &order {
        let (p, s) = (dots[i], sizes[i]);
        let o = NUMBER_OFFSET_PX;
        let corners = [
            Rect::from_min_size(Pos2::new(p.x + o, p.y - o - s.y), s),
            Rect::from_min_size(Pos2::new(p.x - o - s.x, p.y - o - s.y), s),
            Rect::from_min_size(Pos2::new(p.x + o, p.y + o), s),
            Rect::from_min_size(Pos2::new(p.x - o - s.x, p.y + o), s),
        ];
        // then every place on a grid of lines and half-number columns, nearest the dot first
        let steps = (area.height() / (s.y + LABEL_GAP_PX)).ceil() as i32;
        let columns = (area.width() / (s.x / 2.0)).ceil() as i32;
        let mut grid: Vec<Rect> = (-steps..=steps)
            .flat_map(|k| {
                let dy = k as f32 * (s.y + LABEL_GAP_PX);
                (0..=columns).flat_map(move |j| {
                    let dx = j as f32 * s.x / 2.0;
                    [
                        corners[0].translate(Vec2::new(dx, dy)),
                        corners[1].translate(Vec2::new(-dx, dy)),
                    ]
                })
            })
            .collect();
        grid.sort_by(|a, b| a.distance_to_pos(p).total_cmp(&b.distance_to_pos(p)));
        let stepped = grid.into_iter();
        let free = |r: &Rect| {
            area.contains_rect(*r)
                && !dots.iter().any(|&d| collides(dot_box(d), *r))
                && !lines.iter().any(|l| collides(*l, *r))
                && !placed.iter().flatten().any(|q| collides(*q, *r))
        };
        let rect = corners
            .into_iter()
            .chain(stepped)
            .map(|r| clamp_into(r, area))
            .find(free)
            .unwrap_or_else(|| clamp_into(corners[0], area));
        placed[i] = Some(rect);
    }
    placed.into_iter().flatten().collect()
}

/// Lays out one lever in `rect`; speeds share the vertical scale `(lo, hi)`. `measure` gives a
/// text's size in a font (egui's fonts in the window, the same in the tests).
pub(super) fn layout_lever(
    rect: Rect,
    title: &str,
    nodes: &[Node],
    (lo, hi): (f64, f64),
    measure: &mut impl FnMut(&str, FontId) -> Vec2,
) -> LeverLayout {
    let edge = rect.shrink(LABEL_GAP_PX);
    let title = Rect::from_min_size(
        rect.left_top() + Vec2::new(6.0, 4.0),
        measure(title, title_font()),
    );
    let name_sizes: Vec<Vec2> = nodes
        .iter()
        .map(|n| measure(&name_text(n), name_font()))
        .collect();
    let number_sizes: Vec<Vec2> = nodes
        .iter()
        .map(|n| measure(&number_text(n), number_font()))
        .collect();
    let number_h = number_sizes.iter().map(|s| s.y).fold(0.0, f32::max);
    let (x0, x1) = nodes
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), n| (a.min(n.x), b.max(n.x)));
    let (left, right) = (rect.left() + SIDE_MARGIN_PX, rect.right() - SIDE_MARGIN_PX);
    let xs: Vec<f32> = nodes
        .iter()
        .map(|n| left + ((n.x - x0) / (x1 - x0).max(1e-9)) as f32 * (right - left))
        .collect();
    // the names' rows first: how many there are sets how low the lever may go
    let probe = Rect::from_min_max(Pos2::new(edge.left(), 0.0), Pos2::new(edge.right(), 0.0));
    let (_, rows) = place_names(&xs, &name_sizes, probe);
    let row_h = name_sizes.iter().map(|s| s.y).fold(0.0, f32::max) + LABEL_GAP_PX;
    let names_top = edge.bottom() - rows as f32 * row_h;
    let inner = Rect::from_min_max(
        Pos2::new(
            left,
            title.bottom() + number_h + NUMBER_OFFSET_PX + LABEL_GAP_PX,
        ),
        Pos2::new(right, names_top - 4.0),
    );
    let (names, _) = place_names(
        &xs,
        &name_sizes,
        Rect::from_min_max(Pos2::new(edge.left(), names_top), edge.max),
    );
    let py = |w: f64| inner.bottom() - ((w - lo) / (hi - lo).max(1e-9)) as f32 * inner.height();
    let dots: Vec<Pos2> = nodes
        .iter()
        .zip(&xs)
        .map(|(n, &x)| Pos2::new(x, py(n.speed)))
        .collect();
    let number_area = Rect::from_min_max(
        Pos2::new(edge.left(), title.bottom() + LABEL_GAP_PX),
        Pos2::new(edge.right(), names_top - LABEL_GAP_PX),
    );
    let member_lines = member_lines(&dots, inner);
    let arrows: Vec<Rect> = nodes
        .iter()
        .zip(&dots)
        .filter_map(|(n, &p)| {
            torque_arrow(n).map(|v| Rect::from_two_pos(p, p + v).expand(ARROW_HALF_WIDTH_PX))
        })
        .collect();
    let lines: Vec<Rect> = member_lines.iter().chain(&arrows).copied().collect();
    let numbers = place_numbers(&dots, &number_sizes, &lines, number_area);
    LeverLayout {
        inner,
        title,
        dots,
        names,
        numbers,
        member_lines,
        arrows,
    }
}
