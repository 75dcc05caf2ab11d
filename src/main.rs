//! The `keen` command line: parses arguments, calls one library function per
//! subcommand, prints its result. No capability lives here (see ARCHITECTURE.md).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::output::{print_err, print_out};

mod cli_output;

/// The one way the binary writes: results to stdout ([`print_out`]), diagnostics to stderr
/// ([`print_err`]); no `print!` elsewhere, because `print!` panics (exit 101) when the reader of
/// stdout has gone away.
///
/// A closed stdout (`keen plan … | head -1`) ends the process at once, with no message and
/// exit 0, whatever the command's verdict would have been: ripgrep's rule (its `main` exits
/// 0 on `BrokenPipe`). The reader took what it wanted and closed the pipe on purpose; a
/// message or a failure code would only break `set -o pipefail` scripts. Any other failure
/// to write stdout (a full disk) loses results: it is reported, exit 2. A failing stderr is
/// ignored, as there is nowhere left to say so.
///
/// Colour (`--color`) is decided once per stream, before the command runs ([`output::init`]),
/// and added to diagnostics on the way out ([`cli_output::paint`]).
mod output {
    use std::io::{IsTerminal, Write};
    use std::sync::atomic::{AtomicBool, Ordering};

    use crate::cli_output::{paint, ColorChoice};

    static COLOUR_OUT: AtomicBool = AtomicBool::new(false);
    static COLOUR_ERR: AtomicBool = AtomicBool::new(false);

    /// Decides, for stdout and stderr each, whether its text is coloured.
    pub fn init(choice: ColorChoice) {
        let no_color = std::env::var_os("NO_COLOR");
        let term = std::env::var_os("TERM");
        let decide =
            |terminal: bool| choice.enabled(terminal, no_color.as_deref(), term.as_deref());
        COLOUR_OUT.store(decide(std::io::stdout().is_terminal()), Ordering::Relaxed);
        COLOUR_ERR.store(decide(std::io::stderr().is_terminal()), Ordering::Relaxed);
    }

    /// `text`, painted when `colour` says so.
    fn styled<'a>(text: &'a str, colour: &AtomicBool) -> std::borrow::Cow<'a, str> {
        if colour.load(Ordering::Relaxed) {
            paint(text).into()
        } else {
            text.into()
        }
    }

    /// Writes a result to stdout (see the module docs for a closed stdout).
    pub fn print_out(text: &str) {
        let text = styled(text, &COLOUR_OUT);
        let mut o = std::io::stdout().lock();
        if let Err(e) = o.write_all(text.as_bytes()).and_then(|()| o.flush()) {
            stdout_failed(&e);
        }
    }

    /// Writes a diagnostic to stderr.
    pub fn print_err(text: &str) {
        let text = styled(text, &COLOUR_ERR);
        let _ = std::io::stderr().lock().write_all(text.as_bytes());
    }

    /// Ends the process after stdout failed: quietly with exit 0 on a closed pipe, else
    /// with the error and exit 2.
    pub fn stdout_failed(e: &std::io::Error) -> ! {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(i32::from(keen::exit::OK));
        }
        print_err(&format!("error: cannot write to standard output: {e}\n"));
        std::process::exit(i32::from(keen::exit::INPUT));
    }
}

// Every stage allocates many small nodes (syntax trees, plans, zones); mimalloc serves them
// faster than the system allocator (domain-lang's parse + lower bench: see its README
// figures), and the sweep's memory stays within its limits.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// keen: timeline-based planning with verification and validation built in.
#[derive(Parser)]
#[command(name = "keen", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Colour the diagnostics: auto, on a terminal unless NO_COLOR is set; always; never.
    #[arg(long, global = true, value_enum, default_value_t = cli_output::ColorChoice::Auto)]
    color: cli_output::ColorChoice,
}

/// Output format shared by every subcommand that prints a result.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    #[default]
    Text,
    Json,
}

/// `keen verify --dc`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum DcRoutes {
    Native,
    Game,
    Both,
}

/// The values of `--semantics`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum SemanticsArg {
    Standard,
    Instantaneous,
}

/// The values of `--variant` (`keen gen`, `keen sweep`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum VariantArg {
    /// The paper's rover family.
    Plain,
    /// The same instances with a power bus and a rechargeable battery.
    Resources,
}

impl VariantArg {
    /// The one mapping of the flag's values to the library's variants.
    fn get(self) -> keen::rover::Variant {
        match self {
            VariantArg::Plain => keen::rover::Variant::Plain,
            VariantArg::Resources => keen::rover::Variant::Resources,
        }
    }
}

/// `--semantics`, the same flag on every command that judges, builds or runs a controller.
#[derive(Clone, Copy, Debug, clap::Args)]
struct SemanticsFlag {
    /// When the controller may react to an observation: standard, strictly after it (the
    /// default); instantaneous, at the same instant (UPPAAL-TIGA's reading, the paper's
    /// setting). A controller runs only under the semantics it was synthesized in.
    #[arg(long, value_enum, default_value_t = SemanticsArg::Standard)]
    semantics: SemanticsArg,
}

impl SemanticsFlag {
    /// The one mapping of the flag's values to the library's semantics.
    fn get(self) -> keen::planner::temporal::Semantics {
        use keen::planner::temporal::Semantics;
        match self.semantics {
            SemanticsArg::Standard => Semantics::Standard,
            SemanticsArg::Instantaneous => Semantics::InstantaneousReaction,
        }
    }
}

#[derive(Subcommand)]
enum Command {
    // Each subcommand is one variant here and one library call in `run`.
    /// The pipeline: parse, check, plan, verify (independent validator), dynamic
    /// controllability (native STNU check and timed game), controller, 20 simulated runs, and
    /// a report (src/pipeline/mod.rs).
    ///
    /// Exit 0 with a plan and its controller (or the stage of --only passed), 1 when there is
    /// no plan, it is not controllable, or a cross-check failed, 2 on input errors, 3 when a
    /// planning limit stops the search. The game route undecided within its limits is
    /// reported and does not change the exit code: the native verdict decides.
    #[command(
        after_help = "Example:\n  keen plan --domain problems/rover/p2-w2-f10/rover.ddl --problem problems/rover/p2-w2-f10/rover.pdl\n  keen plan --domain rover.ddl --problem rover.pdl --out-dir out/ --format json\n  keen plan --domain rover.ddl --problem rover.pdl --only dc --game-timeout 1"
    )]
    Plan {
        /// The domain file (.ddl).
        #[arg(long)]
        domain: std::path::PathBuf,
        /// The problem file (.pdl).
        #[arg(long)]
        problem: std::path::PathBuf,
        /// Write the plan (JSON, planner/PLAN_FORMAT.md) to this file.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Write plan.json, model.xta, model.xml, model.q, controller.json and report.md here.
        #[arg(long)]
        out_dir: Option<std::path::PathBuf>,
        /// Output format: the text report, or everything as one JSON document.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Stop after this stage.
        #[arg(long, value_parser = ["plan", "verify", "dc"])]
        only: Option<String>,
        /// Search the time-optimal strategy when the game route is winning.
        #[arg(long)]
        optimal: bool,
        /// Search seed: 0 keeps the heuristic order, others shuffle ties deterministically.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Planning time limit in seconds (default 60).
        #[arg(long)]
        timeout: Option<f64>,
        /// Time limit of one game solve in seconds (default 10: a safety net; the state limit
        /// is the budget, and keeps the report deterministic).
        #[arg(long)]
        game_timeout: Option<f64>,
        /// Symbolic-state limit of one game solve (default 20000).
        #[arg(long)]
        max_states: Option<usize>,
        /// Skip the game route (the native DC check alone).
        #[arg(long)]
        no_game: bool,
        /// auto: the game's winning strategy when the game route wins, else the STNU
        /// dispatcher; dispatcher: always the STNU dispatcher.
        #[arg(long, value_parser = ["auto", "dispatcher"], default_value = "auto")]
        controller: String,
        /// Simulated runs against random nature (as many again against the adversary).
        #[arg(long, default_value_t = 20)]
        runs: usize,
        /// Seed of the simulations.
        #[arg(long, default_value_t = 1)]
        sim_seed: u64,
        /// Accept a consistent plan that is not dynamically controllable (with a warning; the
        /// pipeline then stops after the DC stages, exit 1).
        #[arg(long)]
        allow_non_dc: bool,
        /// Fill every planned timeline from the origin to the horizon (keen's stricter rule);
        /// by default a timeline's head and tail stay open, as in PLATINUm.
        #[arg(long)]
        complete_timelines: bool,
        #[command(flatten)]
        semantics: SemanticsFlag,
    },
    /// Verify a plan file against its domain and problem (independent validator) and judge
    /// its dynamic controllability: natively (STNU check), by its timed game, or both.
    ///
    /// Prints each verdict with its time; with --explain, a negative verdict's reason: the
    /// native conflict cycle and the game's counter-strategy. The game of an invalid plan is
    /// not run (it proves nothing).
    ///
    /// Exit 0 when valid and DC, 1 when not valid or not DC (or when native and game
    /// disagree: a BUG, reported on stderr), 3 when the game is unknown within --max-states
    /// and nothing says not DC, 2 on input errors.
    #[command(
        after_help = "Example:\n  keen verify --domain problems/rover/p1-w1-f0/rover.ddl --problem problems/rover/p1-w1-f0/rover.pdl --plan plan.json\n  keen verify --domain rover.ddl --problem rover.pdl --plan plan.json --dc native --semantics instantaneous --explain --format json"
    )]
    Verify {
        /// The domain file (.ddl).
        #[arg(long)]
        domain: std::path::PathBuf,
        /// The problem file (.pdl).
        #[arg(long)]
        problem: std::path::PathBuf,
        /// The plan: keen's JSON, or PLATINUm's plan2tiga text (told apart by content).
        #[arg(long)]
        plan: std::path::PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// The DC routes: the native STNU check, the timed game, or both (which must agree).
        #[arg(long, value_enum, default_value_t = DcRoutes::Both)]
        dc: DcRoutes,
        #[command(flatten)]
        semantics: SemanticsFlag,
        /// When not DC, print why: the native conflict cycle, the game's counter-strategy.
        #[arg(long)]
        explain: bool,
        /// Symbolic-state limit of the game.
        #[arg(long, default_value_t = keen::pipeline::PipelineOptions::default().max_states)]
        max_states: usize,
    },
    /// Parse, resolve and validate a domain (and a problem); print diagnostics and a summary.
    ///
    /// Exit 0 when valid (warnings allowed), 2 on errors or unreadable files.
    #[command(
        after_help = "Example:\n  keen check --domain problems/rover/p1-w1-f0/rover.ddl --problem problems/rover/p1-w1-f0/rover.pdl\n  keen check --domain gecko.ddl --format json"
    )]
    Check {
        /// The domain file (.ddl); it may also hold the problem.
        #[arg(long)]
        domain: std::path::PathBuf,
        /// The problem file (.pdl).
        #[arg(long)]
        problem: Option<std::path::PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Also report which values each timeline can reach from the initial facts, by one
        /// reachability query per value on the domain's StateVar automata (keen::reachability).
        #[arg(long)]
        reachability: bool,
    },
    /// Check reachability queries (`E<> φ`, `A[] φ`, `A[] not deadlock`) and solve timed games
    /// (`control: A<> φ`, `control: A[ φ U ψ ]`, `control: A[] φ`, `control_t*: …`) on a UPPAAL model.
    ///
    /// Exit 0 when every query is satisfied, 1 when one is not, 2 on bad input (or an
    /// unsupported query), 3 when --timeout or --max-states stopped a search first.
    #[command(
        after_help = "Example:\n  keen solve tga/tests/data/fischer_n4_k2.xta -q \"E<> P(1).cs\" --trace\n  keen solve model.xml --query model.q --format json\n  keen solve tga/tests/data/games/production_cell_2.xta --query tga/tests/data/games/production_cell.q --print-strategy --strategy s.json"
    )]
    Solve {
        /// The model (.xta or .xml).
        model: std::path::PathBuf,
        /// A .q file of queries (one per line).
        #[arg(long = "query")]
        query_file: Option<std::path::PathBuf>,
        /// One query, e.g. "E<> P(1).cs" (also --query-text).
        #[arg(short = 'q', long = "query-text")]
        query: Option<String>,
        /// Print the symbolic and concrete traces.
        #[arg(long)]
        trace: bool,
        /// Time limit per query, in seconds.
        #[arg(long)]
        timeout: Option<f64>,
        /// Limit on stored symbolic states per query.
        #[arg(long)]
        max_states: Option<usize>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        /// Games: write the strategies of winning `control:` queries as JSON to this file.
        #[arg(long = "strategy")]
        strategy_out: Option<std::path::PathBuf>,
        /// Games: print the strategies in UPPAAL-TIGA's format.
        #[arg(long)]
        print_strategy: bool,
        /// Games: solve `control:` queries for the minimal worst-case time.
        #[arg(long)]
        optimal: bool,
    },
    /// Write one instance of a problem family (the rover family of DESIGN §7).
    ///
    /// Without --out, prints the domain followed by the problem (one valid DDL.3 file)
    /// on stdout; with --out DIR, writes DIR/rover.ddl and DIR/rover.pdl.
    #[command(
        after_help = "Example:\n  keen gen rover --pictures 3 --windows 2 --flex 10 --out problems/rover/p3-w2-f10\n  keen gen rover --variant resources --pictures 2 --windows 2 --flex 10 --out problems/rover-resources/p2-w2-f10"
    )]
    Gen {
        /// Problem family.
        #[arg(value_parser = ["rover"])]
        family: String,
        /// Member of the family: plain (the paper's), or resources (the same instance with a
        /// power bus the camera and the radio share and a battery each picture drains and
        /// each Recharging refills; problems/rover-resources/README.md).
        #[arg(long, value_enum, default_value_t = VariantArg::Plain)]
        variant: VariantArg,
        /// Number of pictures to take and communicate (1-10; the paper sweeps 1-5).
        #[arg(long)]
        pictures: u32,
        /// Number of orbiter visibility windows (1 to 2*pictures+2; the paper sweeps 1-4).
        #[arg(long)]
        windows: u32,
        /// End tolerance in seconds of every uncontrollable activity (0-100; the paper uses 0, 10, 20).
        #[arg(long)]
        flex: u32,
        /// Directory to write rover.ddl and rover.pdl into (created if missing).
        #[arg(long)]
        out: Option<std::path::PathBuf>,
    },
    /// Check the dynamic controllability of an STNU (CSTNU Tool GraphML `.stnu`, or keen's
    /// text format: planner/src/temporal/FORMAT.md).
    ///
    /// Prints the verdict, the conflict (--explain) and the check time; exit 0 when DC,
    /// 1 when not DC, 2 on bad input.
    #[command(
        after_help = "Example:\n  keen dc net.stnu --algorithm morris --explain\n  keen dc plan.stnu --dispatchable plan-dispatch.json --format json"
    )]
    Dc {
        /// The network file.
        file: std::path::PathBuf,
        /// DC-checking algorithm: Morris 2014 (cubic) or RUL⁻ (fast).
        #[arg(long, value_parser = ["morris", "rul"], default_value = "rul")]
        algorithm: String,
        #[command(flatten)]
        semantics: SemanticsFlag,
        /// Print the conflict (a semi-reducible negative cycle of original links) when not DC.
        #[arg(long)]
        explain: bool,
        /// Write the dispatchable form (JSON) to this file when DC.
        #[arg(long, value_name = "OUT")]
        dispatchable: Option<std::path::PathBuf>,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Build the plan controller: validate the plan, check dynamic controllability natively,
    /// write controller.json: the STNU dispatcher over the dispatchable form, or with
    /// `--kind strategy` the winning strategy of the plan's timed game (the paper's controller).
    ///
    /// Exit 0 written, 1 not DC (the conflict is printed), game lost or invalid plan, 2 input
    /// errors, 3 the game solver reached --timeout.
    #[command(
        after_help = "Example:\n  keen synthesize --domain rover.ddl --problem rover.pdl --plan plan.json --out controller.json\n  keen synthesize --kind strategy --timeout 30 --domain d.ddl --problem p.pdl --plan plan.json --out controller.json"
    )]
    Synthesize {
        /// Domain file.
        #[arg(long)]
        domain: std::path::PathBuf,
        /// Problem file.
        #[arg(long)]
        problem: std::path::PathBuf,
        /// Plan JSON (from `keen plan --out`).
        #[arg(long)]
        plan: std::path::PathBuf,
        /// Where to write controller.json.
        #[arg(long)]
        out: std::path::PathBuf,
        /// `dispatcher` (STNU dispatcher) or `strategy` (timed-game strategy).
        #[arg(long, default_value = "dispatcher", value_parser = ["dispatcher", "strategy"])]
        kind: String,
        /// Time limit of the game solver for `--kind strategy`, seconds.
        #[arg(long, default_value_t = 10)]
        timeout: u64,
        #[command(flatten)]
        semantics: SemanticsFlag,
    },
    /// Play a controller against nature and check every plan constraint on each run.
    ///
    /// Exit 0 with no violation, 1 when some run broke the plan, 2 input errors.
    #[command(
        after_help = "Example:\n  keen simulate --controller controller.json --runs 20 --seed 1 --nature adversarial"
    )]
    Simulate {
        /// controller.json.
        #[arg(long)]
        controller: std::path::PathBuf,
        /// Number of runs.
        #[arg(long, default_value_t = 20)]
        runs: usize,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// random | earliest | latest | adversarial.
        #[arg(long, default_value = "random", value_parser = ["random", "earliest", "latest", "adversarial"])]
        nature: String,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
        #[command(flatten)]
        semantics: SemanticsFlag,
    },
    /// Write the timed game of a plan (Plan, StateVar and Observer automata; the encoding of
    /// `--semantics`, see keen::encode) with its `.q` query, and print the model size.
    ///
    /// The plan is validated first: an invalid plan is refused (exit 1, its violations
    /// listed), as the game of an invalid plan proves nothing. Exit 0 written, 2 input errors.
    #[command(
        after_help = "Example:\n  keen export --plan plan.json --domain rover.ddl --problem rover.pdl --format xta --out model/"
    )]
    Export {
        /// Plan JSON (from `keen plan --out`).
        #[arg(long)]
        plan: std::path::PathBuf,
        /// Domain file.
        #[arg(long)]
        domain: std::path::PathBuf,
        /// Problem file.
        #[arg(long)]
        problem: std::path::PathBuf,
        /// xta (UPPAAL 4 text) | xml (UPPAAL .xml) | plan2tiga (the plan2tiga tool's input).
        #[arg(long, value_parser = ["xta", "xml", "plan2tiga"], default_value = "xta")]
        format: String,
        /// Output directory.
        #[arg(long)]
        out: std::path::PathBuf,
        #[command(flatten)]
        semantics: SemanticsFlag,
    },
    /// The executive: JSON lines on stdin (observations) and stdout (commands); see
    /// src/exec/PROTOCOL.md.
    #[command(
        after_help = "Example:\n  echo '{\"now\": 5}' | keen execute --controller controller.json"
    )]
    Execute {
        /// controller.json.
        #[arg(long)]
        controller: std::path::PathBuf,
        #[command(flatten)]
        semantics: SemanticsFlag,
    },
    /// The paper's benchmark (§6): every rover instance of the grid through the pipeline, in
    /// parallel; results.csv, results.md (Figures 4-8 as tables), one SVG chart per figure
    /// and a self-contained report.html in --out.
    ///
    /// A failing, panicking or timed-out instance is a row of the results, never the end of
    /// the sweep. Exit 0 when the files are written, 2 on bad options.
    #[command(
        after_help = "Example:\n  keen sweep --out sweep/\n  keen sweep --pictures 1..2 --windows 1,2 --flex 0,10 --runs 5 --jobs 2 --out small/\n  keen sweep --variant plain,resources --pictures 1..3 --out with-resources/"
    )]
    Sweep {
        /// Members of the rover family to run, each over the whole grid: `plain` (the
        /// paper's), `resources`, or both (`plain,resources`: the tables gain the resource
        /// rows).
        #[arg(long, value_enum, value_delimiter = ',', default_value = "plain")]
        variant: Vec<VariantArg>,
        /// Picture counts: `3`, `1..5`, `1,2,4`.
        #[arg(long, default_value = "1..5")]
        pictures: String,
        /// Visibility window counts.
        #[arg(long, default_value = "1..4")]
        windows: String,
        /// End tolerances of the uncontrollable activities, seconds.
        #[arg(long, default_value = "0,10,20")]
        flex: String,
        /// Simulated runs per controller.
        #[arg(long, default_value_t = 20)]
        runs: usize,
        /// Seed of the simulations.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Worker threads (default: the number of cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Wall-time budget of one instance, seconds (the planner gets half of it).
        #[arg(long, default_value_t = 60.0)]
        timeout: f64,
        /// Search-node limit of the planner (deterministic, unlike the time limits).
        #[arg(long, default_value_t = 100_000)]
        max_nodes: u64,
        /// Symbolic-state limit of one game solve (deterministic).
        #[arg(long, default_value_t = keen::pipeline::PipelineOptions::default().max_states)]
        max_states: usize,
        /// Wall-time limit of one game solve, seconds (a safety net behind --max-states).
        #[arg(long, default_value_t = 10.0)]
        game_timeout: f64,
        /// Output directory.
        #[arg(long)]
        out: std::path::PathBuf,
        #[command(flatten)]
        semantics: SemanticsFlag,
    },
    /// Print the long explanation of a diagnostic code (`error[E0209]` in `keen check`'s
    /// output): what it means, an example that raises it, and the fix.
    ///
    /// Exit 0 when the code is known, 2 when it is not (with the nearest known code).
    #[command(
        after_help = "Example:\n  keen explain E0209\n  keen explain --list\n  keen explain --markdown > docs/codes.md"
    )]
    Explain {
        /// The code, as diagnostics print it (`E0209`, `W0405`; case does not matter).
        #[arg(required_unless_present_any = ["list", "markdown"])]
        code: Option<String>,
        /// List every code with its one-line summary.
        #[arg(long, conflicts_with_all = ["code", "markdown"])]
        list: bool,
        /// Print every explanation as Markdown (the source of docs/codes.md).
        #[arg(long, conflicts_with = "code")]
        markdown: bool,
    },
}

/// `keen explain`: the explanations are the library's ([`keen::domain_lang::codes`]); this
/// only picks and prints.
fn explain(code: Option<&str>, list: bool, markdown: bool) -> ExitCode {
    use keen::domain_lang::codes;
    if markdown {
        print_out(&codes::render_markdown());
        return ExitCode::from(keen::exit::OK);
    }
    if list {
        let mut out = String::new();
        for c in codes::CODES {
            let retired = if c.retired { " (retired)" } else { "" };
            out.push_str(&format!("{}  {}{retired}\n", c.code, c.summary));
        }
        print_out(&out);
        return ExitCode::from(keen::exit::OK);
    }
    let code = code.unwrap_or_default();
    match codes::find(code) {
        Some(c) => {
            print_out(&c.render_text());
            ExitCode::from(keen::exit::OK)
        }
        None => {
            let hint = match codes::suggest(code) {
                Some(near) => format!("\n  = help: did you mean `{near}`?"),
                None => String::new(),
            };
            print_err(&format!(
                "error: `{code}` is not a diagnostic code of keen{hint}\n  = note: `keen explain --list` lists them\n"
            ));
            ExitCode::from(keen::exit::INPUT)
        }
    }
}

fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Explain {
            code,
            list,
            markdown,
        } => explain(code.as_deref(), list, markdown),
        Command::Plan {
            domain,
            problem,
            out,
            out_dir,
            format,
            only,
            optimal,
            seed,
            timeout,
            game_timeout,
            max_states,
            no_game,
            controller,
            runs,
            sim_seed,
            allow_non_dc,
            complete_timelines,
            semantics,
        } => {
            use keen::pipeline::{ControllerChoice, Only};
            let req = keen::plan_cmd::PlanRequest {
                domain,
                problem,
                out,
                out_dir,
                json: format == Format::Json,
                seed,
                timeout,
                allow_non_dc,
                only: only.map(|o| match o.as_str() {
                    "plan" => Only::Plan,
                    "verify" => Only::Verify,
                    _ => Only::Dc,
                }),
                optimal,
                no_game,
                controller: if controller == "dispatcher" {
                    ControllerChoice::Dispatcher
                } else {
                    ControllerChoice::Auto
                },
                game_timeout,
                max_states,
                runs,
                sim_seed,
                semantics: semantics.get(),
                complete_timelines,
            };
            let o = keen::plan_cmd::plan_command(&req);
            print_out(&o.stdout);
            print_err(&o.stderr);
            ExitCode::from(o.code)
        }
        Command::Verify {
            domain,
            problem,
            plan,
            format,
            dc,
            semantics,
            explain,
            max_states,
        } => {
            use keen::plan_cmd::{DcRoutes as Routes, VerifyRequest};
            let o = keen::plan_cmd::verify_command(&VerifyRequest {
                domain,
                problem,
                plan,
                json: format == Format::Json,
                dc: match dc {
                    DcRoutes::Native => Routes::Native,
                    DcRoutes::Game => Routes::Game,
                    DcRoutes::Both => Routes::Both,
                },
                semantics: semantics.get(),
                explain,
                max_states: Some(max_states),
            });
            print_out(&o.stdout);
            print_err(&o.stderr);
            ExitCode::from(o.code)
        }
        Command::Check {
            domain,
            problem,
            format,
            reachability,
        } => match keen::check::check_files_with(&domain, problem.as_deref(), reachability) {
            Ok(report) => {
                match format {
                    Format::Text => print_out(&keen::check::render_text(&report)),
                    Format::Json => {
                        print_out(&format!("{:#}\n", keen::check::render_json(&report)))
                    }
                }
                ExitCode::from(if report.is_valid() {
                    keen::exit::OK
                } else {
                    keen::exit::INPUT
                })
            }
            Err(e) => {
                print_err(&format!("error: {e}\n"));
                ExitCode::from(keen::exit::INPUT)
            }
        },
        Command::Solve {
            model,
            query_file,
            query,
            trace,
            timeout,
            max_states,
            format,
            strategy_out,
            print_strategy,
            optimal,
        } => {
            let limits = tga::reach::Limits {
                max_states,
                timeout: timeout
                    .filter(|t| t.is_finite() && *t >= 0.0)
                    .map(std::time::Duration::from_secs_f64),
            };
            let req = tga::reach::SolveRequest {
                model,
                query_file,
                query,
                limits,
                trace,
            };
            let game = tga::game::ControlOptions {
                strategy_out,
                print_strategy,
                optimal,
            };
            match tga::game::solve_command(&req, &game) {
                Ok(o) => {
                    match format {
                        Format::Text => print_out(&o.text),
                        Format::Json => print_out(&format!("{:#}\n", o.json)),
                    }
                    ExitCode::from(o.exit_code)
                }
                Err(e) => {
                    print_err(&format!("error: {e}\n"));
                    ExitCode::from(keen::exit::INPUT)
                }
            }
        }
        Command::Gen {
            family: _,
            variant,
            pictures,
            windows,
            flex,
            out,
        } => {
            let params = keen::rover::RoverParams {
                pictures,
                windows,
                flex,
            };
            match keen::rover::gen_command(params, variant.get(), out.as_deref()) {
                Ok(text) => {
                    print_out(&text);
                    ExitCode::from(keen::exit::OK)
                }
                Err(e) => {
                    print_err(&format!("error: {e}\n"));
                    ExitCode::from(keen::exit::INPUT)
                }
            }
        }
        Command::Dc {
            file,
            algorithm,
            semantics,
            explain,
            dispatchable,
            format,
        } => {
            use keen::planner::temporal::Algorithm;
            let o = keen::dc::run(&keen::dc::DcRequest {
                file,
                algorithm: if algorithm == "morris" {
                    Algorithm::Morris
                } else {
                    Algorithm::Rul
                },
                semantics: semantics.get(),
                explain,
                dispatchable,
                json: format == Format::Json,
            });
            print_out(&o.stdout);
            ExitCode::from(o.exit_code)
        }
        Command::Synthesize {
            domain,
            problem,
            plan,
            out,
            kind,
            timeout,
            semantics,
        } => {
            let opts = keen::tga::game::SolveOptions {
                timeout: Some(std::time::Duration::from_secs(timeout)),
                ..Default::default()
            };
            let strategy = (kind == "strategy").then_some(&opts);
            let o = keen::exec::synthesize_kind_command(
                &domain,
                &problem,
                &plan,
                &out,
                strategy,
                semantics.get(),
            );
            print_out(&o.stdout);
            print_err(&o.stderr);
            ExitCode::from(o.code)
        }
        Command::Simulate {
            controller,
            runs,
            seed,
            nature,
            format,
            semantics,
        } => {
            use keen::exec::Nature;
            let nature = match nature.as_str() {
                "earliest" => Nature::Earliest,
                "latest" => Nature::Latest,
                "adversarial" => Nature::Adversarial,
                _ => Nature::Random,
            };
            let o = keen::exec::simulate_command(
                &controller,
                runs,
                seed,
                nature,
                format == Format::Json,
                semantics.get(),
            );
            print_out(&o.stdout);
            print_err(&o.stderr);
            ExitCode::from(o.code)
        }
        Command::Export {
            plan,
            domain,
            problem,
            format,
            out,
            semantics,
        } => {
            use keen::encode::ExportFormat;
            let format = match format.as_str() {
                "xml" => ExportFormat::Xml,
                "plan2tiga" => ExportFormat::Plan2tiga,
                _ => ExportFormat::Xta,
            };
            let o = keen::encode::export_command(
                &plan,
                &domain,
                &problem,
                format,
                semantics.get(),
                &out,
            );
            print_out(&o.stdout);
            print_err(&o.stderr);
            ExitCode::from(o.code)
        }
        Command::Sweep {
            variant,
            pictures,
            windows,
            flex,
            runs,
            seed,
            jobs,
            timeout,
            max_nodes,
            max_states,
            game_timeout,
            out,
            semantics,
        } => {
            let req = keen::sweep::SweepRequest {
                variants: variant.into_iter().map(VariantArg::get).collect(),
                pictures,
                windows,
                flex,
                runs,
                seed,
                jobs,
                timeout,
                max_nodes,
                max_states,
                game_timeout,
                out,
                semantics: semantics.get(),
            };
            let o = keen::sweep::sweep_command(&req);
            print_out(&o.stdout);
            print_err(&o.stderr);
            ExitCode::from(o.code)
        }
        Command::Execute {
            controller,
            semantics,
        } => {
            use keen::exec::ExecuteError;
            let stdin = std::io::stdin();
            match keen::exec::execute_command(
                &controller,
                semantics.get(),
                stdin.lock(),
                std::io::stdout().lock(),
                std::io::stderr(),
            ) {
                Ok(code) => ExitCode::from(code),
                Err(ExecuteError::Output(e)) => output::stdout_failed(&e),
                Err(e @ ExecuteError::Controller(_)) => {
                    print_err(&e.to_string());
                    ExitCode::from(keen::exit::INPUT)
                }
                Err(e) => {
                    print_err(&format!("error: {e}\n"));
                    ExitCode::from(keen::exit::INPUT)
                }
            }
        }
    }
}

fn main() -> ExitCode {
    use clap::{CommandFactory, FromArgMatches};
    let color = cli_output::ColorChoice::from_args(std::env::args_os());
    let matches = Cli::command().color(color.for_clap()).get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    output::init(cli.color);
    run(cli)
}
