//! gearopt command line: parse, dispatch to the subcommand (`src/cli/`, one file each),
//! exit codes, Ctrl-C. Every computation and every output format lives in the library.

mod cli;

use clap::{Parser, Subcommand};
use cli::{diagnose, friction_sensitivity, geometry, init, merge, modes, optimize, paper, simulate, statics, sweep};
use std::io::Write;

#[derive(Parser)]
#[command(
    name = "gearopt",
    version,
    about = "Spur-gear tip relief vs sliding friction: static and dynamic mesh model, optimizer, diagnosis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Involute geometry, line of action and single-pair stiffness of the pair.
    Geometry(geometry::GeometryArgs),
    /// Static loaded tooth contact: STE, load sharing, k_i = N_i/δ, Harris maps.
    Static(statics::StaticArgs),
    /// Dynamic periodic steady state of one operating point (seed eqs. 1–13).
    Simulate(Box<simulate::SimulateArgs>),
    /// Model-vs-measurement diagnosis of a measurement set (measurement format v1).
    Diagnose(diagnose::DiagnoseArgs),
    /// Dynamic sweep over torque (and speed), in parallel, with CSV + JSON + plots.
    Sweep(sweep::SweepArgs),
    /// Join the shard folders of `sweep --shard K/N` into the unsharded sweep output.
    Merge(merge::MergeArgs),
    /// Optimise relief amount and length for an objective file (the main job).
    Optimize(optimize::OptimizeArgs),
    /// Reproduce the seed paper: Figs. 2–16, claims table, sensitivity, report.
    Paper(paper::PaperArgs),
    /// Re-optimize an objective for each μ_avg of a list: the optimum relief against friction.
    FrictionSensitivity(friction_sensitivity::FrictionSensitivityArgs),
    /// Natural frequencies and mode shapes (housing DOFs included), Campbell diagram.
    Modes(modes::ModesArgs),
    /// Write an annotated template that runs as written: a gear-pair config, an objective or a relief file.
    Init(init::InitArgs),
}

/// How a subcommand ended when it did not fail (README, "Exit codes").
pub enum Outcome {
    /// Exit code 0.
    Done,
    /// `optimize`: the run worked, but no evaluated design satisfies the constraints (the
    /// report is written; nothing is recommended).
    NoFeasibleDesign,
    /// `diagnose`: an unexplained residual remains.
    Unexplained,
}

/// Exit code of `optimize` when no evaluated design satisfies the objective's constraints.
const EXIT_NO_FEASIBLE_DESIGN: i32 = 3;
/// Exit code of `diagnose` when an unexplained residual remains.
const EXIT_UNEXPLAINED: i32 = 4;
/// Exit code of refused input or a failed run.
const EXIT_ERROR: i32 = 2;
/// Exit code after SIGINT/SIGTERM (128 + signal number, the shell convention).
const EXIT_INTERRUPTED: i32 = 130;

fn run() -> anyhow::Result<Outcome> {
    let done = |r: anyhow::Result<()>| r.map(|()| Outcome::Done);
    match Cli::parse().command {
        Command::Geometry(a) => done(geometry::run(a)),
        Command::Static(a) => done(statics::run(a)),
        Command::Simulate(a) => done(simulate::run(*a)),
        Command::Sweep(a) => done(sweep::run(a)),
        Command::Merge(a) => done(merge::run(a)),
        Command::Optimize(a) => optimize::run(a),
        Command::Diagnose(a) => diagnose::run(a),
        Command::Paper(a) => done(paper::run(a)),
        Command::FrictionSensitivity(a) => done(friction_sensitivity::run(a)),
        Command::Modes(a) => done(modes::run(a)),
        Command::Init(a) => done(init::run(a)),
    }
}

fn main() {
    // No output of this process may be, contain or lie inside one of its inputs.
    gearopt::report::protect_inputs();
    // SIGINT/SIGTERM: exit 130 at once (a handler in the signal itself, no thread) until
    // the first report folder is staged; from then on a handler thread also removes the
    // folders being staged, so that a killed run leaves no `.name.tmp-*` behind. Starting
    // that thread costs a process that writes no folder (`simulate --json`) 0.1–15 ms of
    // its few ms under load (issue 28, docs/performance.md).
    let now = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        let _ = signal_hook::flag::register_conditional_shutdown(sig, EXIT_INTERRUPTED, now.clone());
    }
    // `ctrlc::set_handler` installs its own sigaction for SIGINT/SIGTERM, which replaces
    // signal-hook's: from then on only the cleaning thread runs (the flag `now` stays set
    // but its handler is no longer called).
    gearopt::report::before_first_staging(|| {
        let _ = ctrlc::set_handler(|| {
            gearopt::report::remove_staged();
            std::process::exit(EXIT_INTERRUPTED);
        });
    });
    match run() {
        Ok(Outcome::Done) => {}
        Ok(Outcome::NoFeasibleDesign) => std::process::exit(EXIT_NO_FEASIBLE_DESIGN),
        Ok(Outcome::Unexplained) => std::process::exit(EXIT_UNEXPLAINED),
        Err(e) => {
            // a closed stderr is ignored: the exit code still tells
            let mut err = std::io::stderr().lock();
            let _ = writeln!(err, "error: {}", cli::errors::flag_names(&e));
            if cli::errors::wants_force(&e) {
                let _ = writeln!(err, "hint: pass --force to replace it");
            }
            std::process::exit(EXIT_ERROR);
        }
    }
}
