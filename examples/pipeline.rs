//! From a domain file to a controller: the whole pipeline of `keen plan` as a library call.
//!
//! ```sh
//! cargo run --release --example pipeline -- problems/rover/p2-w2-f10/rover.ddl problems/rover/p2-w2-f10/rover.pdl out/
//! ```
//! Without arguments it runs the bundled rover problem p2-w2-f10 and writes into the system's
//! temporary directory. It prints the report, writes plan.json, model.xta/.xml/.q,
//! controller.json and report.md, then loads controller.json back and plays it against
//! nature's latest choices.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use keen::exec::{simulate, Controller, Nature};
use keen::pipeline::{render_text, Pipeline, PipelineOptions};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let default = root.join("problems/rover/p2-w2-f10");
    let domain = args
        .first()
        .map_or(default.join("rover.ddl"), PathBuf::from);
    let problem = args.get(1).map_or(default.join("rover.pdl"), PathBuf::from);
    let out = args.get(2).map_or(
        std::env::temp_dir().join("keen-example-pipeline"),
        PathBuf::from,
    );

    // Every stage has its limits; the game route gets one second here.
    let pipeline = Pipeline::new(PipelineOptions {
        game_timeout: Some(Duration::from_secs(1)),
        ..PipelineOptions::default()
    });
    let report = match pipeline.run(&domain, &problem) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(e.exit_code());
        }
    };
    print!("{}", render_text(&report));
    match report.write_dir(&out) {
        Ok(files) => {
            for f in files {
                println!("wrote {}", f.display());
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(e.exit_code());
        }
    }

    // The controller is a file another process can load: do so and run it once more.
    if report.controller.is_some() {
        let text = std::fs::read_to_string(out.join("controller.json")).expect("just written");
        let controller = Controller::from_json(&text).expect("a controller the pipeline wrote");
        let latest = simulate(&controller, Nature::Latest, 1, 0);
        println!(
            "controller.json reloaded: against nature's latest choices the plan takes {:.3}, {} violation(s)",
            latest.max, latest.violations
        );
    }
    ExitCode::from(report.exit_code())
}
