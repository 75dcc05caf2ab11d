//! The rover benchmark family of the paper (DESIGN §7), generated in our DDL.3 / PDL dialect.
//!
//! One instance is fixed by three numbers, and by nothing else (no randomness): `pictures` N
//! (1–5 in the paper), visibility `windows` K (1–4) and `flex` F (0, 10, 20 s of end tolerance).
//! Its domain depends on N (the horizon `150 + 100·(N−1)`) and F (the duration bounds
//! `[10, 10+F]` of the uncontrollable activities GoingTo, MovingTo, TakingPicture and
//! Communicating); its problem adds the initial state, the K Visible windows of the external
//! OrbiterVisibility timeline and the N picture goals. The domain text depends on (N, F) only,
//! so the four instances that differ in K share a byte-identical domain.
//!
//! The encoding of the paper's operative rules C1–C5, the window layout and the
//! worst-case-duration argument are documented in `problems/rover/README.md`.
//!
//! The [`Variant::Resources`] member of the family adds resources to the same instances
//! (same N, K, F, windows and goals): a renewable power bus that the camera and the radio
//! cannot draw from together, and a battery that every picture drains and that only a
//! `Recharging` of the rover's charger refills, through the `PRODUCTION` that triggers it.
//! The battery holds one picture's energy and a little more, so every picture after the first
//! needs a recharge before it ([`RoverParams::recharges_needed`]), and the recharges make
//! the two-picture instances with F = 20 infeasible although their plain twins are not
//! ([`RoverParams::min_worst_case_horizon_with_recharges`]). Documented in
//! `problems/rover-resources/README.md`.
//!
//! ```
//! use keen::rover::{generate, RoverParams};
//!
//! let inst = generate(RoverParams { pictures: 2, windows: 3, flex: 10 }).unwrap();
//! assert_eq!(inst.name, "p2-w3-f10");
//! assert_eq!(inst.horizon, 250);
//! assert_eq!(inst.windows.len(), 3);
//! assert!(inst.domain_text.contains("VALUE <u> GoingTo(?x, ?y) [10, 20]"));
//! assert!(inst.problem_text.contains("(DOMAIN ROVER_P2_F10)"));
//! // The resource variant of the same instance.
//! use keen::rover::{generate_variant, Variant};
//! let res = generate_variant(RoverParams { pictures: 2, windows: 3, flex: 10 }, Variant::Resources).unwrap();
//! assert!(res.domain_text.contains("COMP_TYPE ConsumableResource BatteryType (0, 100)"));
//! assert!(res.problem_text.contains("(DOMAIN ROVER_RES_P2_F10)"));
//! // Invalid parameters are errors, never panics.
//! assert!(generate(RoverParams { pictures: 0, windows: 1, flex: 0 }).is_err());
//! ```

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

/// File name of an instance's domain inside its directory.
pub const DOMAIN_FILE: &str = "rover.ddl";
/// File name of an instance's problem inside its directory.
pub const PROBLEM_FILE: &str = "rover.pdl";

/// Largest number of pictures the generator accepts: coordinates and file ids of the
/// pictures stay inside the domain's parameter types up to this many.
pub const MAX_PICTURES: u32 = 10;
/// Largest end tolerance (seconds) the generator accepts.
pub const MAX_FLEX: u32 = 100;
/// Minimal duration (seconds) of every uncontrollable activity.
pub const MIN_ACTIVITY: u32 = 10;
/// Shortest Visible window the layout makes: the longest Communicating of the sweep (30 s)
/// plus the 1 s of `ComIdle` that must follow it before the horizon, plus 1 s of slack.
pub const MIN_WINDOW: u32 = 32;

/// Flex values of the paper's sweep.
pub const FAMILY_FLEX: [u32; 3] = [0, 10, 20];
/// Picture counts of the paper's sweep.
pub const FAMILY_PICTURES: std::ops::RangeInclusive<u32> = 1..=5;
/// Window counts of the paper's sweep.
pub const FAMILY_WINDOWS: std::ops::RangeInclusive<u32> = 1..=4;

/// Capacity of the resource variant's power bus (`RenewableResource PowerBusType`).
pub const POWER_CAPACITY: i64 = 10;
/// Power the camera draws while `TakingPicture`.
pub const CAMERA_POWER: i64 = 6;
/// Power the radio draws while `Communicating`: with the camera's, above the bus's capacity,
/// so a picture and a communication never overlap.
pub const RADIO_POWER: i64 = 5;
/// The battery's level bounds `(min, max)` (`ConsumableResource BatteryType (0, 100)`); in
/// the two-number form the level starts at `max`: the battery starts full.
pub const BATTERY_LEVELS: (i64, i64) = (0, 100);
/// Energy one picture takes from the battery (at the start of its `TakingPicture`).
pub const PICTURE_DRAIN: i64 = 60;
/// Energy one `Recharging` gives back (at its end). Equal to the drain and more than the
/// 40 units the battery keeps after a picture, so between two pictures exactly one recharge
/// fits below the battery's maximum, and none before the first.
pub const RECHARGE_AMOUNT: i64 = 60;
/// Duration (seconds) of a `Recharging`. It is controllable, unlike the other activities:
/// its `PRODUCTION` ends with it (`EQUALS`), which in the standard semantics the executive
/// could not do at an instant nature chooses; and ending together is what makes two
/// productions of one recharge overflow the battery (an instant's `2 × 60` above any level
/// the battery can have), so a recharge yields one production, however the planner unifies.
pub const RECHARGE_DURATION: u32 = 20;

// The energy rules the documentation states, kept true at compile time: the camera and the
// radio fit the bus alone, not together; the battery holds one picture and not two; one
// recharge fits after a picture, none before the first, and two between pictures overflow.
const _: () = {
    let (min, max) = BATTERY_LEVELS;
    assert!(CAMERA_POWER <= POWER_CAPACITY && RADIO_POWER <= POWER_CAPACITY);
    assert!(CAMERA_POWER + RADIO_POWER > POWER_CAPACITY);
    assert!(max - min >= PICTURE_DRAIN && max - min < 2 * PICTURE_DRAIN);
    assert!(max - PICTURE_DRAIN + RECHARGE_AMOUNT <= max);
    assert!(max + RECHARGE_AMOUNT > max);
    assert!(max - PICTURE_DRAIN + 2 * RECHARGE_AMOUNT > max);
};

/// A member of the rover family: the paper's instances, or the same instances with
/// resources.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Variant {
    /// The paper's family: state variables only.
    #[default]
    Plain,
    /// The same instances with a power bus (renewable) and a battery (consumable) that
    /// recharges.
    Resources,
}

impl Variant {
    /// Every variant, plain first.
    pub const ALL: [Variant; 2] = [Variant::Plain, Variant::Resources];

    /// The word of the command line (`--variant resources`) and of the reports.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Plain => "plain",
            Variant::Resources => "resources",
        }
    }

    /// The folder of its bundled instances under `problems/`.
    pub fn folder(self) -> &'static str {
        match self {
            Variant::Plain => "rover",
            Variant::Resources => "rover-resources",
        }
    }

    /// The name of an instance among all variants (a sweep row's): `p{N}-w{K}-f{F}` for the
    /// plain family, `res-p{N}-w{K}-f{F}` for the resource variant.
    pub fn instance_name(self, params: &RoverParams) -> String {
        match self {
            Variant::Plain => params.name(),
            Variant::Resources => format!("res-{}", params.name()),
        }
    }

    /// The `--variant` option that generates it, empty for the plain family (the paper's
    /// command line, unchanged).
    fn option(self) -> &'static str {
        match self {
            Variant::Plain => "",
            Variant::Resources => " --variant resources",
        }
    }

    /// Prefix of its domain and problem names.
    fn prefix(self) -> &'static str {
        match self {
            Variant::Plain => "ROVER",
            Variant::Resources => "ROVER_RES",
        }
    }
}

impl std::fmt::Display for Variant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The three numbers that fix one rover instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RoverParams {
    /// Number of pictures to take and communicate (N).
    pub pictures: u32,
    /// Number of Visible windows of the orbiter (K).
    pub windows: u32,
    /// End tolerance F in seconds: uncontrollable activities last `[10, 10+F]`.
    pub flex: u32,
}

/// Why a [`RoverParams`] does not describe an instance.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RoverError {
    /// N outside `1..=MAX_PICTURES`.
    #[error("--pictures must be between 1 and {MAX_PICTURES}, got {0}")]
    Pictures(u32),
    /// K outside `1..=2·N+2`.
    #[error(
        "--windows must be between 1 and {max} for {pictures} picture(s), got {windows} \
         (more windows would leave Visible windows shorter than {MIN_WINDOW} s in a horizon of {horizon} s)"
    )]
    Windows {
        /// The requested K.
        windows: u32,
        /// The requested N.
        pictures: u32,
        /// The largest K allowed for this N.
        max: u32,
        /// The horizon of this N.
        horizon: u32,
    },
    /// F above `MAX_FLEX`.
    #[error("--flex must be between 0 and {MAX_FLEX} seconds, got {0}")]
    Flex(u32),
    /// Writing an instance's files failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file or directory that could not be written.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
}

impl RoverParams {
    /// The 60 instances of the paper's sweep, in the order N, K, F.
    pub fn family() -> impl Iterator<Item = RoverParams> {
        FAMILY_PICTURES.flat_map(|pictures| {
            FAMILY_WINDOWS.flat_map(move |windows| {
                FAMILY_FLEX.into_iter().map(move |flex| RoverParams {
                    pictures,
                    windows,
                    flex,
                })
            })
        })
    }

    /// Checks the ranges; every other method assumes a valid instance.
    pub fn validate(&self) -> Result<(), RoverError> {
        if !(1..=MAX_PICTURES).contains(&self.pictures) {
            return Err(RoverError::Pictures(self.pictures));
        }
        if self.flex > MAX_FLEX {
            return Err(RoverError::Flex(self.flex));
        }
        let max = self.max_windows();
        if !(1..=max).contains(&self.windows) {
            return Err(RoverError::Windows {
                windows: self.windows,
                pictures: self.pictures,
                max,
                horizon: self.horizon(),
            });
        }
        Ok(())
    }

    /// The instance's name, also its directory under `problems/rover/`: `p{N}-w{K}-f{F}`.
    pub fn name(&self) -> String {
        format!("p{}-w{}-f{}", self.pictures, self.windows, self.flex)
    }

    /// Planning horizon in seconds: `150 + 100·(N−1)`.
    pub fn horizon(&self) -> u32 {
        self.pictures
            .saturating_sub(1)
            .saturating_mul(100)
            .saturating_add(150)
    }

    /// Largest K for this N: `2·N + 2`. Up to `2·N + 1` every window lasts at least 40 s with
    /// NotVisible gaps of at least 10 s; at `2·N + 2` (only N=1, K=4 in the sweep) windows are
    /// at least [`MIN_WINDOW`] s long and gaps at least 5 s, because 4·(40+10) s do not fit
    /// in 150 s.
    pub fn max_windows(&self) -> u32 {
        self.pictures.saturating_mul(2).saturating_add(2)
    }

    /// Longest duration of an uncontrollable activity: `10 + F`.
    pub fn max_activity(&self) -> u32 {
        self.flex.saturating_add(MIN_ACTIVITY)
    }

    /// The shortest horizon in which a plan survives nature making every uncontrollable
    /// activity last its longest: `2 + 4·N·(10+F)`. The rules force one sequential chain per
    /// picture (GoingTo, MovingTo, TakingPicture, MovingTo back before the next GoingTo) and a
    /// last Communicating after the last picture, which takes the place of the last MovingTo
    /// back; the initial `At(0, 0)` lasts at least 1 s and so does the `ComIdle` that must
    /// follow the last Communicating before the horizon. A dynamically controllable plan
    /// exists only if this is at most the horizon: for F = 20 it is not from N = 3 on.
    pub fn min_worst_case_horizon(&self) -> u32 {
        self.pictures
            .saturating_mul(4)
            .saturating_mul(self.max_activity())
            .saturating_add(2)
    }

    /// Recharges the resource variant needs: the battery starts full, holds the energy of
    /// `⌊(max − min) / drain⌋` pictures, and each recharge buys one more, so `N − 1`
    /// (each before a picture, none before the first: a recharge then would overflow).
    pub fn recharges_needed(&self) -> u32 {
        let (min, max) = BATTERY_LEVELS;
        let deficit = i64::from(self.pictures) * PICTURE_DRAIN - (max - min);
        let r = (deficit.max(0) + RECHARGE_AMOUNT - 1) / RECHARGE_AMOUNT;
        u32::try_from(r).unwrap_or(u32::MAX)
    }

    /// [`min_worst_case_horizon`](Self::min_worst_case_horizon) of the resource variant:
    /// plus `20·r` for the [`recharges_needed`](Self::recharges_needed). A `Recharging`
    /// needs the rover still and the PTU in its safe position (0, 0), so it overlaps no
    /// drive, PTU move or picture of the chain, and the recharges are one timeline's, so they
    /// do not overlap each other; all end before the last picture starts. A dynamically
    /// controllable plan exists only if this is at most the horizon: in the sweep it is not
    /// for N = 2, F = 20 (262 > 250) although the plain instance's 242 fits, nor wherever the
    /// plain instance is infeasible.
    pub fn min_worst_case_horizon_with_recharges(&self) -> u32 {
        self.recharges_needed()
            .saturating_mul(RECHARGE_DURATION)
            .saturating_add(self.min_worst_case_horizon())
    }
}

/// One picture goal: take picture `file` at `(x, y)` with the PTU at `(pan, tilt)`, then
/// communicate it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Picture {
    /// File id of the picture, `1..=N`.
    pub file: u32,
    /// Robot position x.
    pub x: i32,
    /// Robot position y.
    pub y: i32,
    /// PTU pan angle (degrees).
    pub pan: i32,
    /// PTU tilt angle (degrees).
    pub tilt: i32,
}

/// One Visible window of the orbiter, `[start, end]` in seconds; the NotVisible gap before it
/// starts where the previous window (or the horizon) starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    /// Start of the NotVisible gap before the window.
    pub gap_start: u32,
    /// Start of the Visible window (end of the gap).
    pub start: u32,
    /// End of the Visible window.
    pub end: u32,
}

/// A generated instance: its data and the two file texts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RoverInstance {
    /// The parameters it was generated from.
    pub params: RoverParams,
    /// The member of the family.
    pub variant: Variant,
    /// `p{N}-w{K}-f{F}`, the directory name under `problems/rover/` (the variant's
    /// [`Variant::folder`]).
    pub name: String,
    /// Horizon in seconds.
    pub horizon: u32,
    /// The picture goals, file ids `1..=N`.
    pub pictures: Vec<Picture>,
    /// The Visible windows in time order; the last one ends at the horizon.
    pub windows: Vec<Window>,
    /// File name of the domain ([`DOMAIN_FILE`]).
    pub domain_file: &'static str,
    /// File name of the problem ([`PROBLEM_FILE`]).
    pub problem_file: &'static str,
    /// Text of the DDL.3 domain.
    pub domain_text: String,
    /// Text of the PDL problem.
    pub problem_text: String,
}

/// Picture i (1-based) is taken at `(2i, 1 + (3i mod 5))` with the PTU at
/// `(15i, 5 + 10·(i mod 3))`: locations are distinct (distinct x) and never the start
/// `(0, 0)`, angles are never `(0, 0)`, and all stay inside the domain's parameter types for
/// i ≤ MAX_PICTURES. All are positive, so every problem binding is a plain literal `?v = n`.
fn picture(i: u32) -> Picture {
    let n = i as i32;
    Picture {
        file: i,
        x: 2 * n,
        y: 1 + (3 * n) % 5,
        pan: 15 * n,
        tilt: 5 + 10 * (n % 3),
    }
}

/// The horizon is cut into K periods `[⌊jH/K⌋, ⌊(j+1)H/K⌋)`; each period opens with a
/// NotVisible gap of a fifth of its length (rounded to nearest, but short enough to leave a
/// window of [`MIN_WINDOW`] s) and is Visible for the rest, so the windows cover about 80 %
/// of the horizon and the last one ends at the horizon.
fn windows(params: &RoverParams) -> Vec<Window> {
    let h = params.horizon();
    let k = params.windows;
    (0..k)
        .map(|j| {
            let gap_start = j * h / k;
            let end = (j + 1) * h / k;
            let len = end - gap_start;
            // `len >= 37` for every valid K (K <= 2N+2), so the gap is at least 5 s.
            let gap = ((len + 2) / 5).min(len - MIN_WINDOW);
            Window {
                gap_start,
                start: gap_start + gap,
                end,
            }
        })
        .collect()
}

/// Generates the instance of `params` (deterministic: the same params give the same bytes).
pub fn generate(params: RoverParams) -> Result<RoverInstance, RoverError> {
    generate_variant(params, Variant::Plain)
}

/// Generates the `variant` of the instance of `params` (deterministic).
pub fn generate_variant(
    params: RoverParams,
    variant: Variant,
) -> Result<RoverInstance, RoverError> {
    params.validate()?;
    let pictures: Vec<Picture> = (1..=params.pictures).map(picture).collect();
    let windows = windows(&params);
    let domain_text = domain_text(&params, variant);
    let problem_text = problem_text(&params, variant, &pictures, &windows);
    Ok(RoverInstance {
        params,
        variant,
        name: params.name(),
        horizon: params.horizon(),
        pictures,
        windows,
        domain_file: DOMAIN_FILE,
        problem_file: PROBLEM_FILE,
        domain_text,
        problem_text,
    })
}

impl RoverInstance {
    /// Domain followed by problem: one file the grammar accepts (`file := domain [problem]`).
    pub fn combined_text(&self) -> String {
        format!("{}\n{}", self.domain_text, self.problem_text)
    }

    /// Writes [`DOMAIN_FILE`] and [`PROBLEM_FILE`] into `dir` (created if missing) and
    /// returns their paths.
    pub fn write_to(&self, dir: &Path) -> Result<[PathBuf; 2], RoverError> {
        let io = |path: &Path, e: std::io::Error| RoverError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let domain = dir.join(self.domain_file);
        let problem = dir.join(self.problem_file);
        fs::write(&domain, &self.domain_text).map_err(|e| io(&domain, e))?;
        fs::write(&problem, &self.problem_text).map_err(|e| io(&problem, e))?;
        Ok([domain, problem])
    }
}

/// What `keen gen rover [--variant V]` does: with `out`, writes the two files there and
/// returns a line naming them; without, returns the combined domain and problem text for
/// stdout.
pub fn gen_command(
    params: RoverParams,
    variant: Variant,
    out: Option<&Path>,
) -> Result<String, RoverError> {
    let inst = generate_variant(params, variant)?;
    match out {
        None => Ok(inst.combined_text()),
        Some(dir) => {
            let [d, p] = inst.write_to(dir)?;
            Ok(format!("wrote {} and {}\n", d.display(), p.display()))
        }
    }
}

fn domain_name(p: &RoverParams, v: Variant) -> String {
    format!("{}_P{}_F{}", v.prefix(), p.pictures, p.flex)
}

/// The resource variant's additions to the plain domain, at their places in its text (all
/// empty for the plain family, whose text stays the paper's).
#[derive(Default)]
struct ResourceParts {
    header: String,
    types: String,
    components: String,
    picture_targets: String,
    picture_relations: String,
    picture_bindings: String,
    com_targets: String,
    com_relations: String,
    com_bindings: String,
    synchronizations: String,
}

impl ResourceParts {
    fn of(v: Variant) -> ResourceParts {
        if v == Variant::Plain {
            return ResourceParts::default();
        }
        let (min, max) = BATTERY_LEVELS;
        ResourceParts {
            header: format!(
                "\
// Resource variant: a power bus of capacity {POWER_CAPACITY} (camera {CAMERA_POWER}, radio {RADIO_POWER}: never together),
// a battery with levels [{min}, {max}], full at the start, that each picture drains by {PICTURE_DRAIN}
// and each Recharging ({RECHARGE_DURATION} s, controllable) refills by {RECHARGE_AMOUNT}; explained in
// problems/rover-resources/README.md.
"
            ),
            types: format!(
                "
\tCOMP_TYPE RenewableResource PowerBusType ({POWER_CAPACITY})

\tCOMP_TYPE ConsumableResource BatteryType ({min}, {max})

\tCOMP_TYPE SingletonStateVariable ChargerType (ChargerIdle(), Recharging())
\t{{
\t\tVALUE ChargerIdle() [1, +INF]
\t\tMEETS {{
\t\t\tRecharging();
\t\t}}

\t\tVALUE Recharging() [{RECHARGE_DURATION}, {RECHARGE_DURATION}]
\t\tMEETS {{
\t\t\tChargerIdle();
\t\t}}
\t}}
"
            ),
            components: "\
\tCOMPONENT PowerBus {FLEXIBLE bus(primitive)} : PowerBusType;
\tCOMPONENT Battery {FLEXIBLE level(primitive)} : BatteryType;
\tCOMPONENT Charger {FLEXIBLE charger(primitive)} : ChargerType;
"
            .into(),
            // The activities hold their power around the uncontrollable activity rather
            // than EQUALS it: an activity's end is the executive's, and in the standard
            // semantics it cannot be scheduled at the instant nature ends the picture.
            picture_targets: "\
\t\t\t// R1: the camera draws from the power bus while it works ...
\t\t\tcd3 PowerBus.bus.REQUIREMENT(?power3);
\t\t\t// ... and the picture takes its energy from the battery when it starts.
\t\t\tcd4 Battery.level.CONSUMPTION(?energy4);
"
            .into(),
            picture_relations: "\t\t\tDURING [0, +INF] [0, +INF] cd3;\n\t\t\tDURING [0, 0] [0, +INF] cd4;\n"
                .into(),
            picture_bindings: format!(
                "\t\t\t?power3 = {CAMERA_POWER};\n\t\t\t?energy4 = {PICTURE_DRAIN};\n"
            ),
            com_targets: "\
\t\t\t// R2: so does the radio: with the camera's, above the bus's capacity.
\t\t\tcd2 PowerBus.bus.REQUIREMENT(?power2);
"
            .into(),
            com_relations: "\t\t\tDURING [0, +INF] [0, +INF] cd2;\n".into(),
            com_bindings: format!("\n\t\t\t?power2 = {RADIO_POWER};\n"),
            synchronizations: format!(
                "
\tSYNCHRONIZE Battery.level
\t{{
\t\t// R3: energy comes back only from the charger, when a Recharging ends.
\t\tVALUE PRODUCTION(?energy)
\t\t{{
\t\t\tcd0 Charger.charger.Recharging();

\t\t\tEQUALS cd0;

\t\t\t?energy = {RECHARGE_AMOUNT};
\t\t}}
\t}}

\tSYNCHRONIZE Charger.charger
\t{{
\t\tVALUE Recharging()
\t\t{{
\t\t\t// R4: the solar panel is deployed: the robot stands still ...
\t\t\tcd0 RobotBase.robot_base.At(?x0, ?y0);
\t\t\t// ... and the PTU is in its safe position (0, 0).
\t\t\tcd1 PTU.ptu.PointingAt(?pan1, ?tilt1);

\t\t\tDURING [0, +INF] [0, +INF] cd0;
\t\t\tDURING [0, +INF] [0, +INF] cd1;

\t\t\t?pan1 = 0;
\t\t\t?tilt1 = 0;
\t\t}}
\t}}
"
            ),
        }
    }
}

fn domain_text(p: &RoverParams, v: Variant) -> String {
    let h = p.horizon();
    let u = p.max_activity();
    let (n, f) = (p.pictures, p.flex);
    let coord = 2 * MAX_PICTURES as i32;
    let r = ResourceParts::of(v);
    format!(
        "\
// Rover benchmark family of the paper (DESIGN §7): domain for {n} picture(s) (horizon {h} s)
// and {f} s of end tolerance on every uncontrollable activity (durations [10, {u}]).
{header}\
// Generated by `keen gen rover{option} --pictures {n} --windows K --flex {f}` (the same for every K);
// do not edit by hand. The encoding is explained in problems/rover/README.md.
DOMAIN {name} {{

\tTEMPORAL_MODULE temporal_module = [0, {h}], {h};

\tPAR_TYPE NumericParameterType coordinate = [-{coord}, {coord}];
\tPAR_TYPE NumericParameterType angle = [-180, 180];
\tPAR_TYPE NumericParameterType file_id = [1, {MAX_PICTURES}];

\tCOMP_TYPE SingletonStateVariable RobotBaseType (At(coordinate, coordinate), GoingTo(coordinate, coordinate))
\t{{
\t\tVALUE At(?x, ?y) [1, +INF]
\t\tMEETS {{
\t\t\tGoingTo(?x1, ?y1);
\t\t}}

\t\tVALUE <u> GoingTo(?x, ?y) [10, {u}]
\t\tMEETS {{
\t\t\tAt(?x1, ?y1);
\t\t\t?x1 = ?x;
\t\t\t?y1 = ?y;
\t\t}}
\t}}

\tCOMP_TYPE SingletonStateVariable PTUType (PointingAt(angle, angle), MovingTo(angle, angle))
\t{{
\t\tVALUE PointingAt(?pan, ?tilt) [1, +INF]
\t\tMEETS {{
\t\t\tMovingTo(?pan1, ?tilt1);
\t\t}}

\t\tVALUE <u> MovingTo(?pan, ?tilt) [10, {u}]
\t\tMEETS {{
\t\t\tPointingAt(?pan1, ?tilt1);
\t\t\t?pan1 = ?pan;
\t\t\t?tilt1 = ?tilt;
\t\t}}
\t}}

\tCOMP_TYPE SingletonStateVariable CameraType (CamIdle(), TakingPicture(file_id, coordinate, coordinate, angle, angle))
\t{{
\t\tVALUE CamIdle() [1, +INF]
\t\tMEETS {{
\t\t\tTakingPicture(?file, ?x, ?y, ?pan, ?tilt);
\t\t}}

\t\tVALUE <u> TakingPicture(?file, ?x, ?y, ?pan, ?tilt) [10, {u}]
\t\tMEETS {{
\t\t\tCamIdle();
\t\t}}
\t}}

\tCOMP_TYPE SingletonStateVariable CommunicationType (ComIdle(), Communicating(file_id))
\t{{
\t\tVALUE ComIdle() [1, +INF]
\t\tMEETS {{
\t\t\tCommunicating(?file);
\t\t}}

\t\tVALUE <u> Communicating(?file) [10, {u}]
\t\tMEETS {{
\t\t\tComIdle();
\t\t}}
\t}}

\tCOMP_TYPE SingletonStateVariable OrbiterVisibilityType (Visible(), NotVisible())
\t{{
\t\tVALUE Visible() [1, +INF]
\t\tMEETS {{
\t\t\tNotVisible();
\t\t}}

\t\tVALUE NotVisible() [1, +INF]
\t\tMEETS {{
\t\t\tVisible();
\t\t}}
\t}}
{types}
\tCOMPONENT RobotBase {{FLEXIBLE robot_base(primitive)}} : RobotBaseType;
\tCOMPONENT PTU {{FLEXIBLE ptu(primitive)}} : PTUType;
\tCOMPONENT Camera {{FLEXIBLE camera(primitive)}} : CameraType;
\tCOMPONENT Communication {{FLEXIBLE communication(primitive)}} : CommunicationType;
\tCOMPONENT OrbiterVisibility {{FLEXIBLE visibility(uncontrollable)}} : OrbiterVisibilityType;
{components}
\tSYNCHRONIZE RobotBase.robot_base
\t{{
\t\t// C1: while the robot moves, the PTU is in its safe position (0, 0).
\t\tVALUE GoingTo(?x, ?y)
\t\t{{
\t\t\tcd0 PTU.ptu.PointingAt(?pan0, ?tilt0);

\t\t\tDURING [0, +INF] [0, +INF] cd0;

\t\t\t?pan0 = 0;
\t\t\t?tilt0 = 0;
\t\t}}
\t}}

\tSYNCHRONIZE Camera.camera
\t{{
\t\tVALUE TakingPicture(?file, ?x, ?y, ?pan, ?tilt)
\t\t{{
\t\t\t// C2: the robot stands still at the picture's location ...
\t\t\tcd0 RobotBase.robot_base.At(?x0, ?y0);
\t\t\t// ... while the PTU points in the picture's direction.
\t\t\tcd1 PTU.ptu.PointingAt(?pan1, ?tilt1);
\t\t\t// C3: once taken, the picture is communicated.
\t\t\tcd2 Communication.communication.Communicating(?file2);
{picture_targets}
\t\t\tDURING [0, +INF] [0, +INF] cd0;
\t\t\tDURING [0, +INF] [0, +INF] cd1;
\t\t\tBEFORE [0, +INF] cd2;
{picture_relations}
\t\t\t?x0 = ?x;
\t\t\t?y0 = ?y;
\t\t\t?pan1 = ?pan;
\t\t\t?tilt1 = ?tilt;
\t\t\t?file2 = ?file;
{picture_bindings}\t\t}}
\t}}

\tSYNCHRONIZE Communication.communication
\t{{
\t\tVALUE Communicating(?file)
\t\t{{
\t\t\t// C4: while communicating, the robot stands still.
\t\t\tcd0 RobotBase.robot_base.At(?x0, ?y0);
\t\t\t// C5: while communicating, the orbiter is visible (an observed window).
\t\t\tcd1 <?> OrbiterVisibility.visibility.Visible();
{com_targets}
\t\t\tDURING [0, +INF] [0, +INF] cd0;
\t\t\tDURING [0, +INF] [0, +INF] cd1;
{com_relations}{com_bindings}\
\t\t}}
\t}}
{synchronizations}\
}}
",
        name = domain_name(p, v),
        header = r.header,
        option = v.option(),
        types = r.types,
        components = r.components,
        picture_targets = r.picture_targets,
        picture_relations = r.picture_relations,
        picture_bindings = r.picture_bindings,
        com_targets = r.com_targets,
        com_relations = r.com_relations,
        com_bindings = r.com_bindings,
        synchronizations = r.synchronizations,
    )
}

fn problem_text(p: &RoverParams, v: Variant, pictures: &[Picture], windows: &[Window]) -> String {
    let h = p.horizon();
    let mut t = String::new();
    let resources = v == Variant::Resources;
    // `write!` into a String cannot fail; the results are ignored for that reason only.
    let _ = writeln!(
        t,
        "// Rover benchmark family of the paper (DESIGN §7), {what}instance {name}: {n} picture(s), \
         {k} visibility window(s), {f} s of end tolerance.\n\
         // Generated by `keen gen rover{option} --pictures {n} --windows {k} --flex {f}`; do not edit by hand.\n\
         PROBLEM {prefix}_P{n}_W{k}_F{f} (DOMAIN {domain})\n{{",
        what = if resources { "resource variant, " } else { "" },
        name = p.name(),
        option = v.option(),
        prefix = v.prefix(),
        n = p.pictures,
        k = p.windows,
        f = p.flex,
        domain = domain_name(p, v),
    );
    t.push_str(if resources {
        "\t// initial state: at the start, PTU in its safe position, camera, radio and charger idle\n\
         \t// (the battery starts full: its level is the domain's)\n"
    } else {
        "\t// initial state: at the start, PTU in its safe position, camera and radio idle\n"
    });
    t.push_str(
        "\tbase0 <fact> RobotBase.robot_base.At(?x0, ?y0) AT [0, 0] [1, +INF] [1, +INF];\n\
         \tptu0 <fact> PTU.ptu.PointingAt(?pan0, ?tilt0) AT [0, 0] [1, +INF] [1, +INF];\n\
         \tcam0 <fact> Camera.camera.CamIdle() AT [0, 0] [1, +INF] [1, +INF];\n\
         \tcom0 <fact> Communication.communication.ComIdle() AT [0, 0] [1, +INF] [1, +INF];\n",
    );
    if resources {
        t.push_str("\tchg0 <fact> Charger.charger.ChargerIdle() AT [0, 0] [1, +INF] [1, +INF];\n");
    }
    t.push_str(
        "\n\
         \t?x0 = 0;\n\
         \t?y0 = 0;\n\
         \t?pan0 = 0;\n\
         \t?tilt0 = 0;\n\
         \n\
         \t// orbiter visibility: observations of the external timeline, covering the horizon\n",
    );
    for (i, w) in windows.iter().enumerate() {
        let j = i + 1;
        let _ = writeln!(
            t,
            "\tnv{j} <fact> OrbiterVisibility.visibility.NotVisible() AT [{s}, {s}] [{e}, {e}] [{d}, {d}];",
            s = w.gap_start,
            e = w.start,
            d = w.start - w.gap_start,
        );
        let _ = writeln!(
            t,
            "\tvw{j} <fact> OrbiterVisibility.visibility.Visible() AT [{s}, {s}] [{e}, {e}] [{d}, {d}];",
            s = w.start,
            e = w.end,
            d = w.end - w.start,
        );
    }
    debug_assert_eq!(windows.last().map(|w| w.end), Some(h));
    for pic in pictures {
        let i = pic.file;
        let _ = write!(
            t,
            "\n\t// picture {i}: taken at ({x}, {y}) with the PTU at ({pan}, {tilt}), then communicated\n\
             \tpic{i} <goal> Camera.camera.TakingPicture(?file{i}, ?x{i}, ?y{i}, ?pan{i}, ?tilt{i}) AT [0, +INF] [1, +INF] [1, +INF];\n\
             \tcom{i} <goal> Communication.communication.Communicating(?cfile{i}) AT [0, +INF] [1, +INF] [1, +INF];\n\
             \tpic{i} BEFORE [0, +INF] com{i};\n\
             \n\
             \t?file{i} = {i};\n\
             \t?x{i} = {x};\n\
             \t?y{i} = {y};\n\
             \t?pan{i} = {pan};\n\
             \t?tilt{i} = {tilt};\n\
             \t?cfile{i} = {i};\n",
            x = pic.x,
            y = pic.y,
            pan = pic.pan,
            tilt = pic.tilt,
        );
    }
    t.push_str("}\n");
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn valid_params() -> impl Strategy<Value = RoverParams> {
        (1..=MAX_PICTURES, 0..=MAX_FLEX).prop_flat_map(|(pictures, flex)| {
            (1..=2 * pictures + 2).prop_map(move |windows| RoverParams {
                pictures,
                windows,
                flex,
            })
        })
    }

    #[test]
    fn family_has_sixty_distinct_instances() {
        let all: Vec<_> = RoverParams::family().collect();
        assert_eq!(all.len(), 60);
        let mut names: Vec<_> = all.iter().map(RoverParams::name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 60);
        assert!(all.iter().all(|p| p.validate().is_ok()));
    }

    #[test]
    fn horizons_match_the_paper() {
        let h: Vec<_> = (1..=5)
            .map(|pictures| {
                RoverParams {
                    pictures,
                    windows: 1,
                    flex: 0,
                }
                .horizon()
            })
            .collect();
        assert_eq!(h, [150, 250, 350, 450, 550]);
    }

    #[test]
    fn worst_case_exceeds_horizon_exactly_from_three_pictures_at_flex_20() {
        for p in RoverParams::family() {
            let infeasible = p.min_worst_case_horizon() > p.horizon();
            assert_eq!(infeasible, p.flex == 20 && p.pictures >= 3, "{}", p.name());
        }
    }

    #[test]
    fn small_window_layout_is_the_documented_one() {
        let w = |pictures, windows| {
            windows_of(RoverParams {
                pictures,
                windows,
                flex: 0,
            })
            .iter()
            .map(|w| (w.gap_start, w.start, w.end))
            .collect::<Vec<_>>()
        };
        assert_eq!(w(1, 1), [(0, 30, 150)]);
        assert_eq!(w(1, 3), [(0, 10, 50), (50, 60, 100), (100, 110, 150)]);
        assert_eq!(
            w(1, 4),
            [(0, 5, 37), (37, 43, 75), (75, 80, 112), (112, 118, 150)]
        );
        assert_eq!(w(2, 3), [(0, 17, 83), (83, 100, 166), (166, 183, 250)]);
    }

    #[test]
    fn every_picture_after_the_first_needs_one_recharge() {
        for pictures in 1..=MAX_PICTURES {
            let p = RoverParams {
                pictures,
                windows: 1,
                flex: 0,
            };
            assert_eq!(p.recharges_needed(), pictures - 1);
        }
    }

    #[test]
    fn recharges_make_only_two_pictures_at_flex_20_infeasible_in_the_sweep() {
        for p in RoverParams::family() {
            let plain = p.min_worst_case_horizon() > p.horizon();
            let resources = p.min_worst_case_horizon_with_recharges() > p.horizon();
            assert!(resources || !plain, "{}", p.name());
            assert_eq!(
                resources && !plain,
                p.pictures == 2 && p.flex == 20,
                "{}",
                p.name()
            );
        }
        let p2 = RoverParams {
            pictures: 2,
            windows: 1,
            flex: 20,
        };
        assert_eq!(
            (
                p2.min_worst_case_horizon(),
                p2.min_worst_case_horizon_with_recharges()
            ),
            (242, 262)
        );
    }

    #[test]
    fn the_resource_variant_adds_to_the_plain_text_only() {
        let p = RoverParams {
            pictures: 2,
            windows: 3,
            flex: 10,
        };
        let plain = generate(p).unwrap();
        let res = generate_variant(p, Variant::Resources).unwrap();
        assert_eq!(res.variant, Variant::Resources);
        assert_eq!((res.name.as_str(), res.horizon), ("p2-w3-f10", 250));
        assert_eq!(res.windows, plain.windows);
        for (a, b, renamed) in [
            (
                &plain.domain_text,
                &res.domain_text,
                "DOMAIN ROVER_RES_P2_F10 {",
            ),
            (
                &plain.problem_text,
                &res.problem_text,
                "PROBLEM ROVER_RES_P2_W3_F10 (DOMAIN ROVER_RES_P2_F10)",
            ),
        ] {
            // Every plain line but the comments and the name, in order.
            let mut rest = b.lines();
            for line in a.lines().filter(|l| !l.trim_start().starts_with("//")) {
                let line = if line.starts_with("DOMAIN ") || line.starts_with("PROBLEM ") {
                    renamed
                } else {
                    line
                };
                assert!(rest.any(|l| l == line), "{line:?} missing or out of order");
            }
        }
        assert!(res
            .domain_text
            .contains("\t\tVALUE Recharging() [20, 20]\n"));
        assert!(res
            .problem_text
            .contains("chg0 <fact> Charger.charger.ChargerIdle() AT [0, 0] [1, +INF] [1, +INF];"));
        assert!(res
            .domain_text
            .contains("`keen gen rover --variant resources --pictures 2 --windows K --flex 10`"));
        assert_eq!(Variant::Resources.instance_name(&p), "res-p2-w3-f10");
        assert_eq!(Variant::Plain.instance_name(&p), "p2-w3-f10");
        let other_k = generate_variant(RoverParams { windows: 1, ..p }, Variant::Resources);
        assert_eq!(other_k.unwrap().domain_text, res.domain_text);
    }

    fn windows_of(p: RoverParams) -> Vec<Window> {
        generate(p).unwrap().windows
    }

    #[test]
    fn out_of_range_parameters_are_rejected() {
        let e = |pictures, windows, flex| {
            generate(RoverParams {
                pictures,
                windows,
                flex,
            })
        };
        assert_eq!(e(0, 1, 0), Err(RoverError::Pictures(0)));
        assert_eq!(e(11, 1, 0), Err(RoverError::Pictures(11)));
        assert_eq!(e(1, 1, 101), Err(RoverError::Flex(101)));
        assert!(matches!(
            e(1, 0, 0),
            Err(RoverError::Windows { max: 4, .. })
        ));
        assert!(matches!(
            e(1, 5, 0),
            Err(RoverError::Windows { max: 4, .. })
        ));
        assert!(e(1, 4, 0).is_ok());
        assert!(e(10, 22, 100).is_ok());
        let msg = e(1, 5, 0).unwrap_err().to_string();
        assert!(msg.contains("--windows must be between 1 and 4"), "{msg}");
    }

    #[test]
    fn domain_depends_on_pictures_and_flex_only() {
        let a = generate(RoverParams {
            pictures: 3,
            windows: 1,
            flex: 10,
        })
        .unwrap();
        let b = generate(RoverParams {
            pictures: 3,
            windows: 4,
            flex: 10,
        })
        .unwrap();
        assert_eq!(a.domain_text, b.domain_text);
        assert_ne!(a.problem_text, b.problem_text);
        let c = generate(RoverParams {
            pictures: 3,
            windows: 1,
            flex: 20,
        })
        .unwrap();
        assert_ne!(a.domain_text, c.domain_text);
    }

    #[test]
    fn every_uncontrollable_activity_has_the_flex_bounds() {
        let inst = generate(RoverParams {
            pictures: 1,
            windows: 1,
            flex: 20,
        })
        .unwrap();
        for v in [
            "GoingTo(?x, ?y)",
            "MovingTo(?pan, ?tilt)",
            "TakingPicture(?file, ?x, ?y, ?pan, ?tilt)",
            "Communicating(?file)",
        ] {
            let line = format!("VALUE <u> {v} [10, 30]");
            assert_eq!(inst.domain_text.matches(&line).count(), 1, "{line}");
        }
        assert_eq!(inst.domain_text.matches("<u>").count(), 4);
    }

    proptest! {
        #[test]
        fn windows_cover_the_horizon_as_specified(p in valid_params()) {
            let inst = generate(p).unwrap();
            let w = &inst.windows;
            prop_assert_eq!(w.len() as u32, p.windows);
            prop_assert_eq!(w[0].gap_start, 0);
            prop_assert_eq!(w.last().unwrap().end, inst.horizon);
            let mut visible = 0;
            for (i, win) in w.iter().enumerate() {
                prop_assert!(win.gap_start < win.start && win.start < win.end);
                if i > 0 {
                    prop_assert_eq!(win.gap_start, w[i - 1].end);
                }
                let (gap, len) = (win.start - win.gap_start, win.end - win.start);
                prop_assert!(len >= MIN_WINDOW && gap >= 5, "window {} gap {}", len, gap);
                if p.windows <= 2 * p.pictures + 1 {
                    prop_assert!(len >= 40 && gap >= 10, "window {} gap {}", len, gap);
                }
                visible += len;
            }
            let coverage = f64::from(visible) / f64::from(inst.horizon);
            // Only N = 1, K = 4 needs the window floor, which lifts it to 85 %.
            let most = if (p.pictures, p.windows) == (1, 4) { 0.86 } else { 0.82 };
            prop_assert!((0.78..=most).contains(&coverage), "coverage {}", coverage);
        }

        #[test]
        fn pictures_are_distinct_and_away_from_the_start(p in valid_params()) {
            let inst = generate(p).unwrap();
            let coord = 2 * MAX_PICTURES as i32;
            for (i, a) in inst.pictures.iter().enumerate() {
                prop_assert!((a.x, a.y) != (0, 0));
                prop_assert!((a.pan, a.tilt) != (0, 0));
                prop_assert!(a.x > 0 && a.y > 0 && a.x <= coord && a.y <= coord);
                prop_assert!(a.pan > 0 && a.tilt > 0 && a.pan <= 180 && a.tilt <= 180);
                for b in &inst.pictures[i + 1..] {
                    prop_assert!((a.x, a.y) != (b.x, b.y));
                    prop_assert!(a.file != b.file);
                }
            }
        }

        #[test]
        fn generation_is_deterministic(p in valid_params()) {
            prop_assert_eq!(generate(p).unwrap(), generate(p).unwrap());
            prop_assert_eq!(
                generate_variant(p, Variant::Resources).unwrap(),
                generate_variant(p, Variant::Resources).unwrap()
            );
        }

        #[test]
        fn problem_text_states_every_window_and_goal(p in valid_params()) {
            let inst = generate(p).unwrap();
            for (i, w) in inst.windows.iter().enumerate() {
                let vw = format!(
                    "vw{} <fact> OrbiterVisibility.visibility.Visible() AT [{s}, {s}] [{e}, {e}]",
                    i + 1, s = w.start, e = w.end
                );
                prop_assert!(inst.problem_text.contains(&vw), "{}", vw);
            }
            for pic in &inst.pictures {
                let goal = format!("pic{0} BEFORE [0, +INF] com{0};", pic.file);
                prop_assert!(inst.problem_text.contains(&goal), "{}", goal);
                let x = format!("?x{} = {};", pic.file, pic.x);
                prop_assert!(inst.problem_text.contains(&x), "{}", x);
            }
            prop_assert_eq!(inst.problem_text.matches("<goal>").count() as u32, 2 * p.pictures);
        }
    }
}
