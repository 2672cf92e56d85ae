//! Contact sheets and clips (`bake --frames`, `--times`, `--clip`): the camera presets, the
//! times chosen by the motion, the clip's time warp and the renderer hook.
//!
//! A contact sheet is a few frames of a baked animation drawn side by side, as in the paper's
//! Figs 13–15: [`sheet_times`] picks them where things happen (the strike, the break-up, the
//! flight, the rest). A clip is an animated GIF of the blast, slowed down where it is fast
//! ([`clip_times`]). Drawing them needs a GPU renderer, which this crate leaves out so
//! that the `bake` binary builds without a graphics stack. The viewer crate implements
//! [`SheetRenderer`] with its wgpu renderer and ships it as the `bake-gpu` binary
//! ([`GPU_BAKE_COMMAND`]); the plain `bake` refuses `--frames` with exit status 2 and prints that
//! command.

use crate::glb::Document;

/// The command that runs `bake` with the renderer that draws contact sheets.
pub const GPU_BAKE_COMMAND: &str = "cargo run --release --bin bake-gpu --";

/// The preset views of the paper's Figs 13 and 14, named after where the fragments go: a sheet
/// turns them to the direction the fragments fly in ([`Motion::flight`]), `+Z` towards `−Z`
/// (out of the charge's side into the room) for a still document.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum View {
    /// From the side the fragments fly towards (inside the room), looking back at the window
    /// and the charge beyond it: the fragments come at the camera (Fig 13).
    #[default]
    Front,
    /// Across the fragments' path, from its right and 30° towards where they go: they fly left
    /// to right through the picture (Fig 14).
    Side,
    /// From the charge's side, looking through the blast at the window: the fragments fly away.
    Back,
    /// Three-quarter view from above, on the room's side.
    Perspective,
}

impl View {
    /// Parses `front`, `side`, `back` or `perspective` (`3/4` is another name for it).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "front" => Some(Self::Front),
            "side" => Some(Self::Side),
            "back" => Some(Self::Back),
            "perspective" | "3/4" => Some(Self::Perspective),
            _ => None,
        }
    }

    /// The name used in file names: `front`, `side`, `back` or `perspective`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Front => "front",
            Self::Side => "side",
            Self::Back => "back",
            Self::Perspective => "perspective",
        }
    }

    /// The camera's yaw (radians about +Y; 0 puts the eye on +Z looking along −Z) and pitch
    /// for fragments flying along the horizontal unit direction `flight` = `[x, z]`.
    pub fn yaw_pitch(self, flight: [f32; 2]) -> (f32, f32) {
        // The yaw whose eye lies along `flight` from the target (the room's side).
        let ahead = flight[0].atan2(flight[1]);
        match self {
            Self::Front => (ahead, 0.10),
            // The eye to the right of the path, turned 30° towards the room (square across
            // it, the wall around a window would hide the pane): the fragments cross the
            // picture left to right.
            Self::Side => (ahead - std::f32::consts::FRAC_PI_2 + 0.52, 0.25),
            Self::Back => (ahead + std::f32::consts::PI, 0.10),
            Self::Perspective => (ahead - 0.75, 0.40),
        }
    }
}

/// When and where a document's bodies move: what sheets and clips choose their times and
/// their cameras' directions from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// The last sample at which no body has moved yet (0 when one moves at once), s: the
    /// scene as it stands when the first wave strikes.
    pub still: f32,
    /// The first sample at which some body has moved, s (`None` for a still document).
    pub first_move: Option<f32>,
    /// The animation's last sample, s (for a bake with contacts, when everything came to rest).
    pub end: f32,
    /// The horizontal direction the moving bodies went, `[x, z]` (unit): the mean of their
    /// displacements from the first sample to the end. `[0, −1]` for a still document.
    pub flight: [f32; 2],
}

/// A body has moved once it is this far from its first sample, m.
pub const MOVED: f32 = 1e-4;

impl Motion {
    /// Reads the motion of `document`'s first animation.
    pub fn of(document: &Document) -> Self {
        let Some(anim) = document.animations.first().filter(|a| !a.times.is_empty()) else {
            return Self {
                still: 0.0,
                first_move: None,
                end: 0.0,
                flight: [0.0, -1.0],
            };
        };
        let end = anim.times.last().copied().unwrap_or(0.0);
        let mut first: Option<usize> = None;
        let mut sum = [0.0f64; 2];
        for track in &anim.tracks {
            let Some(p0) = track.translations.first() else {
                continue;
            };
            let moved = |p: &[f32; 3]| {
                let d = [p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]];
                (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() > MOVED
            };
            if let Some(k) = track.translations.iter().position(moved) {
                first = Some(first.map_or(k, |f| f.min(k)));
            }
            let last = track.translations.last().unwrap_or(p0);
            sum[0] += f64::from(last[0] - p0[0]);
            sum[1] += f64::from(last[2] - p0[2]);
        }
        let len = sum[0].hypot(sum[1]);
        let flight = if len > 1e-9 {
            [(sum[0] / len) as f32, (sum[1] / len) as f32]
        } else {
            [0.0, -1.0]
        };
        let k = first.map(|k| k.min(anim.times.len() - 1));
        Self {
            still: k.map_or(0.0, |k| anim.times[k.saturating_sub(1)]),
            first_move: k.map(|k| anim.times[k]),
            end,
            flight,
        }
    }
}

/// The times of a contact sheet of `frames` tiles (1 to 64), chosen by the motion: the first
/// tile shows the scene as the first wave strikes it ([`Motion::still`]), the last the end of
/// the animation (at rest, with contacts), and those between are spaced geometrically in the
/// time since the strike, from one sample after it to the end: the break-up in the first
/// tiles (milliseconds to tens of milliseconds), the flight in the middle ones. Each time is
/// a sample of the animation (so every tile shows computed poses, not interpolated ones);
/// where the animation has fewer samples after the strike than tiles, they are spread evenly.
/// A still document gets equally spaced times.
pub fn sheet_times(document: &Document, frames: usize) -> Vec<f32> {
    let frames = frames.clamp(1, 64);
    let times: &[f32] = document
        .animations
        .first()
        .map_or(&[], |a| a.times.as_slice());
    let motion = Motion::of(document);
    let even = |from: f32, to: f32| -> Vec<f32> {
        (0..frames)
            .map(|i| {
                if frames == 1 {
                    from
                } else {
                    from + (to - from) * i as f32 / (frames - 1) as f32
                }
            })
            .collect()
    };
    let Some(first_move) = motion.first_move else {
        return even(0.0, motion.end);
    };
    let samples: Vec<f32> = times
        .iter()
        .copied()
        .filter(|&t| t >= motion.still)
        .collect();
    if frames == 1 {
        return vec![motion.still];
    }
    if samples.len() <= frames {
        // Too few samples to choose from: every one, then the last repeated.
        return (0..frames)
            .map(|i| samples[i.min(samples.len() - 1)])
            .collect();
    }
    let (d0, d1) = (first_move - motion.still, motion.end - motion.still);
    let middle = frames - 2;
    let mut out = vec![motion.still];
    for i in 0..middle {
        let f = i as f32 / middle.max(1) as f32;
        let d = d0 * (d1 / d0).powf(f);
        out.push(motion.still + d);
    }
    out.push(motion.end);
    // Each at its nearest sample, later than the one before (the samples are enough).
    let mut k_prev = 0usize;
    for (j, t) in out.iter_mut().enumerate() {
        let nearest = samples
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - *t).abs().total_cmp(&(b.1 - *t).abs()))
            .map_or(0, |(k, _)| k);
        // Room for the tiles still to come.
        let k = nearest
            .max(if j == 0 { 0 } else { k_prev + 1 })
            .min(samples.len() - (frames - j));
        *t = samples[k];
        k_prev = k;
    }
    out
}

/// Clip frames per second of playback (`bake-gpu --clip`).
pub const CLIP_FPS: f32 = 25.0;

/// The slowest a clip plays the blast: this fraction of real time.
pub const CLIP_SLOWEST: f32 = 1.0 / 40.0;

/// How long after the first strike a clip reaches real time, s: the playback speed grows in
/// proportion to the time since the strike from [`CLIP_SLOWEST`] until then.
pub const CLIP_REAL_TIME_AFTER: f32 = 0.5;

/// The animation times of a clip's frames, played at [`CLIP_FPS`]: time-warped so that the
/// blast is slowed down where it is fast and plays in real time where it is slow. Half a
/// second of the scene as it stands before the strike, then from the strike
/// ([`Motion::still`]) the speed `s = (t − still) / CLIP_REAL_TIME_AFTER`, clamped to
/// `[CLIP_SLOWEST, 1]` (one millisecond a frame at first, so the break-up spans tens of
/// frames), to the end of the animation, held for one second. At most `max_frames` frames:
/// a longer animation is cut at that many.
pub fn clip_times(document: &Document, max_frames: usize) -> Vec<f32> {
    let motion = Motion::of(document);
    let frame = 1.0 / CLIP_FPS;
    let hold = (0.5 * CLIP_FPS) as usize;
    let mut out = vec![motion.still; hold];
    let mut t = motion.still;
    while t < motion.end && out.len() < max_frames {
        out.push(t);
        let speed = ((t - motion.still) / CLIP_REAL_TIME_AFTER).clamp(CLIP_SLOWEST, 1.0);
        t += frame * speed;
    }
    // The end held for a second.
    for _ in 0..CLIP_FPS as usize {
        out.push(motion.end);
    }
    out.truncate(max_frames);
    out
}

/// The charge markers of a scene's contact sheets: each charge's position (m) and a marker radius
/// of 5 cm per kg^(1/3) of explosive.
pub fn charge_markers(scene: &crate::scene::LoadedScene) -> Vec<([f32; 3], f32)> {
    scene
        .scene
        .charges
        .iter()
        .map(|c| (c.position.map(|x| x as f32), (0.05 * c.mass.cbrt()) as f32))
        .collect()
}

/// What a contact sheet shows: the document, the charges as markers, the tiles' times and the
/// view.
#[derive(Clone, Copy, Debug)]
pub struct SheetRequest<'a> {
    /// The baked animation.
    pub document: &'a Document,
    /// Each charge as (position in m, marker radius in m).
    pub charges: &'a [([f32; 3], f32)],
    /// The time of each tile, s: 1 to 64 of them ([`sheet_times`] chooses them by the motion).
    pub times: &'a [f32],
    /// The camera preset.
    pub view: View,
    /// Size of one frame, pixels.
    pub tile: [u32; 2],
}

/// What a clip shows: the document, the charges, the frames' times and the view.
#[derive(Clone, Copy, Debug)]
pub struct ClipRequest<'a> {
    /// The baked animation.
    pub document: &'a Document,
    /// Each charge as (position in m, marker radius in m).
    pub charges: &'a [([f32; 3], f32)],
    /// The animation time of each frame, s, played at [`CLIP_FPS`] ([`clip_times`]).
    pub times: &'a [f32],
    /// The camera preset.
    pub view: View,
    /// Frame size, pixels.
    pub size: [u32; 2],
}

/// A renderer of contact sheets and clips (the viewer crate's wgpu renderer is one).
pub trait SheetRenderer {
    /// Draws `request` into one RGBA image.
    ///
    /// # Errors
    /// A one-line reason (no GPU adapter, a device error, an invalid size).
    fn render(&self, request: &SheetRequest<'_>) -> Result<image::RgbaImage, String>;

    /// Draws `request` as an animated GIF, returning the file's bytes.
    ///
    /// # Errors
    /// As [`SheetRenderer::render`].
    fn clip(&self, request: &ClipRequest<'_>) -> Result<Vec<u8>, String>;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glb::{Animation, Node, Track};

    fn node() -> Node {
        Node {
            name: String::new(),
            mesh: None,
            translation: [0.0; 3],
            rotation: [0.0, 0.0, 0.0, 1.0],
        }
    }

    /// A document of `n` samples at 60 per second: one body still until sample `start`, then
    /// flying along −Z at 10 m/s; one that never moves.
    fn flying(n: usize, start: usize) -> Document {
        let times: Vec<f32> = (0..n).map(|k| k as f32 / 60.0).collect();
        let at = |k: usize| {
            let t = times[k] - times[start.min(n - 1)];
            [0.0, 1.0, if k > start { -10.0 * t } else { 0.0 }]
        };
        Document {
            nodes: vec![node(), node()],
            animations: vec![Animation {
                name: "blast".into(),
                times: times.clone(),
                tracks: vec![
                    Track {
                        node: 0,
                        translations: (0..n).map(at).collect(),
                        rotations: vec![[0.0, 0.0, 0.0, 1.0]; n],
                    },
                    Track {
                        node: 1,
                        translations: vec![[3.0, 0.0, 0.0]],
                        rotations: vec![[0.0, 0.0, 0.0, 1.0]],
                    },
                ],
            }],
            ..Document::default()
        }
    }

    #[test]
    fn motion_finds_the_strike_the_end_and_the_direction() {
        let m = Motion::of(&flying(240, 10));
        // Sample 10 is the last still one: the body is at 0 there and moved at sample 11.
        assert_eq!(m.still, 10.0 / 60.0);
        assert_eq!(m.first_move, Some(11.0 / 60.0));
        assert_eq!(m.end, 239.0 / 60.0);
        assert!((m.flight[0]).abs() < 1e-6 && (m.flight[1] + 1.0).abs() < 1e-6);
        let still = Motion::of(&flying(1, 0));
        assert_eq!(still.first_move, None);
    }

    #[test]
    fn sheet_times_start_at_the_strike_and_end_at_the_end() {
        let doc = flying(240, 10);
        let t = sheet_times(&doc, 6);
        assert_eq!(t.len(), 6);
        assert_eq!(t[0], 10.0 / 60.0, "the scene as the wave strikes");
        assert_eq!(t[1], 11.0 / 60.0, "one sample after the strike");
        assert_eq!(t[5], 239.0 / 60.0, "the end");
        let times = &doc.animations[0].times;
        for w in t.windows(2) {
            assert!(w[0] < w[1], "{t:?}");
        }
        for x in &t {
            assert!(times.contains(x), "{x} is a sample");
        }
        // Geometric in the time since the strike: each gap at least as long as the one before.
        let gaps: Vec<f32> = t.windows(2).map(|w| w[1] - w[0]).collect();
        for g in gaps.windows(2) {
            assert!(g[1] >= g[0] - 1.0 / 60.0, "{gaps:?}");
        }
        // Fewer samples than tiles: every sample, the last repeated.
        let short = sheet_times(&flying(14, 10), 6);
        assert_eq!(short.len(), 6);
        assert_eq!(short[0], 10.0 / 60.0);
        assert_eq!(short[5], 13.0 / 60.0);
        assert_eq!(sheet_times(&doc, 1), [10.0 / 60.0]);
    }

    #[test]
    fn clips_are_slow_at_the_strike_and_real_time_later() {
        let doc = flying(600, 30);
        let t = clip_times(&doc, 10_000);
        let still = 30.0 / 60.0;
        assert_eq!(t[0], still);
        assert_eq!(*t.last().unwrap(), 599.0 / 60.0);
        let steps: Vec<f32> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let first = steps.iter().copied().find(|&s| s > 0.0).unwrap();
        assert!((first - CLIP_SLOWEST / CLIP_FPS).abs() < 1e-6, "{first}");
        // A second after the strike it plays in real time.
        let late = t.iter().position(|&x| x > still + 1.0).unwrap();
        assert!(
            (steps[late] - 1.0 / CLIP_FPS).abs() < 1e-4,
            "{}",
            steps[late]
        );
        assert!(steps.iter().all(|&s| s >= 0.0));
        assert_eq!(clip_times(&doc, 20).len(), 20);
    }
}
