//! The panel's timing data: every frame's pass times over the last seconds (the rolling
//! chart), and each mode's latest breakdown into its AO passes (the stacked bars).

use std::collections::{BTreeMap, VecDeque};

use crate::renderer::BEFORE_AO;
use crate::ssao::Mode;
use crate::vk::timer::{ScopeTime, FRAME};

/// How far back the chart reaches.
pub const WINDOW_S: f64 = 5.0;

/// The timer scope of the control panel's own drawing.
pub const PANEL_SCOPE: &str = "panel";

/// Scopes of a frame that are not one mode's AO.
const NOT_AO: [&str; 2] = ["composite", PANEL_SCOPE];

/// What a timed frame computed, kept with its timer until the results are read.
#[derive(Clone, Copy, Debug)]
pub struct TimedFrame {
    pub mode: Mode,
    pub against: Mode,
    /// Both modes ran, each in a scope of its mode's name.
    pub compared: bool,
}

#[derive(Default)]
pub struct Timing {
    /// (seconds since start, pass name, ms) of the frames in the window, oldest first.
    history: VecDeque<(f64, Vec<(String, f64)>)>,
    /// Each mode's AO passes in its latest timed frame, in frame order.
    pub by_mode: BTreeMap<Mode, Vec<(String, f64)>>,
    /// The latest frame's top-level scopes (the frame and its passes), smoothed.
    pub smoothed: Vec<(String, f64)>,
    /// Every pass name seen, in the order first seen: its colour's index.
    names: Vec<String>,
}

/// Adds `ms` to the entry `name` of `list` (a pass timed once per MSAA sample sums).
fn add(list: &mut Vec<(String, f64)>, name: &str, ms: f64) {
    match list.iter_mut().find(|(n, _)| n == name) {
        Some((_, total)) => *total += ms,
        None => list.push((name.to_string(), ms)),
    }
}

impl Timing {
    /// Takes one finished frame's scopes at time `now_s`.
    pub fn push(&mut self, now_s: f64, frame: TimedFrame, scopes: &[ScopeTime]) {
        let mut top = Vec::new();
        for s in scopes.iter().filter(|s| s.depth <= 1) {
            add(&mut top, &s.name, s.ms);
        }
        for (name, ms) in &top {
            match self.smoothed.iter_mut().find(|(n, _)| n == name) {
                Some((_, v)) => *v += (ms - *v) * 0.1,
                None => self.smoothed.push((name.clone(), *ms)),
            }
        }
        self.smoothed.retain(|(n, _)| top.iter().any(|(t, _)| t == n));
        self.history.push_back((now_s, top));
        while self.history.front().is_some_and(|(t, _)| now_s - t > WINDOW_S) {
            self.history.pop_front();
        }
        let modes: &[Mode] = if frame.compared { &[frame.mode, frame.against] } else { &[frame.mode] };
        for &mode in modes {
            self.by_mode.insert(mode, mode_passes(scopes, mode, frame.compared));
        }
        for s in scopes {
            if !self.names.contains(&s.name) {
                self.names.push(s.name.clone());
            }
        }
    }

    /// A stable small number per pass name (its colour in the panel).
    pub fn index_of(&self, name: &str) -> usize {
        self.names.iter().position(|n| n == name).unwrap_or(self.names.len())
    }

    /// The chart's series: per top-level pass, its (seconds ago, ms) points.
    pub fn series(&self, now_s: f64) -> Vec<(String, Vec<[f64; 2]>)> {
        let mut out: Vec<(String, Vec<[f64; 2]>)> = Vec::new();
        for (t, passes) in &self.history {
            for (name, ms) in passes {
                let point = [t - now_s, *ms];
                match out.iter_mut().find(|(n, _)| n == name) {
                    Some((_, points)) => points.push(point),
                    None => out.push((name.clone(), vec![point])),
                }
            }
        }
        out
    }
}

/// `mode`'s AO passes in one frame: the children of its scope when both modes ran, else
/// every top-level pass that is neither before the AO nor after it.
fn mode_passes(scopes: &[ScopeTime], mode: Mode, compared: bool) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    if compared {
        let mut inside = false;
        for s in scopes {
            if s.depth <= 1 {
                inside = s.name == mode.name();
            } else if inside && s.depth == 2 {
                add(&mut out, &s.name, s.ms);
            }
        }
    } else {
        let skip = |n: &str| n == FRAME || BEFORE_AO.contains(&n) || NOT_AO.contains(&n);
        for s in scopes.iter().filter(|s| s.depth == 1 && !skip(&s.name)) {
            add(&mut out, &s.name, s.ms);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scope(name: &str, depth: u32, ms: f64) -> ScopeTime {
        ScopeTime { name: name.into(), depth, ms }
    }

    #[test]
    fn a_compared_frame_splits_by_mode_and_old_frames_leave_the_chart() {
        let scopes = [
            scope(FRAME, 0, 3.0),
            scope("depth pre-pass", 1, 0.5),
            scope("full", 1, 1.0),
            scope("ao full-res", 2, 0.8),
            scope("blur", 2, 0.2),
            scope("deinterleaved", 1, 0.6),
            scope("deinterleave", 2, 0.1),
            scope("ao 16 layers", 2, 0.5),
            scope("composite", 1, 0.1),
        ];
        let mut t = Timing::default();
        let frame = TimedFrame { mode: Mode::Full, against: Mode::Deinterleaved, compared: true };
        t.push(0.0, frame, &scopes);
        assert_eq!(t.by_mode[&Mode::Full], vec![("ao full-res".to_string(), 0.8), ("blur".to_string(), 0.2)]);
        assert_eq!(t.by_mode[&Mode::Deinterleaved].len(), 2);
        t.push(WINDOW_S + 1.0, TimedFrame { compared: false, ..frame }, &[scope(FRAME, 0, 1.0), scope("ao full-res", 1, 0.7)]);
        assert_eq!(t.by_mode[&Mode::Full], vec![("ao full-res".to_string(), 0.7)]);
        let series = t.series(WINDOW_S + 1.0);
        assert!(series.iter().all(|(_, points)| points.len() == 1), "the first frame left the window");
    }
}
