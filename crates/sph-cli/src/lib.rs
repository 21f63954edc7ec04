//! The `sph` command line as a library: run, check and plan SPH impact scenarios written in TOML,
//! draw their results, run studies, and print the scenario format's JSON Schema.
//!
//! [`main_with_args`] is the whole command (the `sph` binary is a thin wrapper around it, and so is
//! the console script of the Python package); [`run::RunRecorder`] writes a run directory as
//! `sph run` does, for the Python bindings' `Simulation.run(out=...)`; [`render::render_pictures`]
//! draws the pictures of `sph render`.
//!
//! Exit codes: 0 success, 1 a run that failed (unstable or I/O), 2 bad input, 130 a run stopped by
//! Ctrl-C (after writing a checkpoint).

pub mod render;
pub mod run;
mod study;

/// This process's rank and the number of ranks of the run: `(0, 1)` unless the `mpi` feature's
/// [`main_with_mpi`] started it under `mpirun` with more than one process.
pub fn rank_and_size() -> (usize, usize) {
    RANKS.get().copied().unwrap_or((0, 1))
}

static RANKS: std::sync::OnceLock<(usize, usize)> = std::sync::OnceLock::new();

/// How long a failing rank waits after its message before it stops every rank, so that `mpirun`
/// can forward the message first.
#[cfg(feature = "mpi")]
const ABORT_GRACE: std::time::Duration = std::time::Duration::from_millis(500);

/// [`main_with_args`] in a process that `mpirun` may have started (the `mpi` feature): MPI is
/// started first and finalised after the command, and on more than one rank a panic of any rank
/// names the rank and stops every rank (MPI_Abort) instead of leaving the others waiting.
#[cfg(feature = "mpi")]
pub fn main_with_mpi<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    use sph_core::ranks::mpi::World;
    use sph_core::ranks::Exchange;
    let Some(universe) = sph_core::ranks::mpi::initialize() else {
        eprintln!("error: MPI was already started in this process");
        return EXIT_FAILED;
    };
    let (rank, size) = (World.rank(), World.size());
    let _ = RANKS.set((rank, size));
    if size > 1 {
        std::panic::set_hook(Box::new(move |info| {
            eprintln!("error: rank {rank} of {size} failed: {info}; stopping every rank");
            // mpirun forwards a rank's stderr through its process manager, which MPI_Abort tears
            // down: without a pause the message was lost in about one run in three (test-mpi.sh).
            std::thread::sleep(ABORT_GRACE);
            World.abort(i32::from(EXIT_FAILED))
        }));
    }
    let code = main_with_args(args);
    drop(universe);
    code
}

use clap::{Parser, Subcommand};
use sph_core::scenario::{parse_scenario_file, Scenario};
use sph_core::ConfigError;
use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(name = "sph", version, about = "3D SPH for solids under impact (Zhou, Liu & Lou 2006)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (or resume one) and write summary.json, energy.csv, particles.csv,
    /// HDF5 snapshots with snapshots.xdmf, and checkpoint.bin.
    Run {
        /// Scenario file.
        #[arg(required_unless_present = "resume")]
        file: Option<PathBuf>,
        /// Output directory (default out/<scenario name>/).
        #[arg(long, conflicts_with = "resume")]
        out: Option<PathBuf>,
        /// Replace the results already in the output directory.
        #[arg(long)]
        force: bool,
        /// No progress on stderr.
        #[arg(long, short)]
        quiet: bool,
        /// Worker threads (default: RAYON_NUM_THREADS or all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Checkpoint interval in seconds of simulated time (default: a tenth of the end time).
        #[arg(long, value_name = "SECONDS")]
        checkpoint_every: Option<f64>,
        /// Continue the run in this directory from its last checkpoint.
        #[arg(long, value_name = "DIR", conflicts_with = "file")]
        resume: Option<PathBuf>,
        /// Do not keep a copy of the last good state (saves about 170 bytes per particle); a run
        /// the health check stops then writes the failed state as its final one.
        #[arg(long)]
        no_last_good: bool,
        /// Under mpirun: every rank holds every particle (the replicated state) instead of only
        /// its own particles and their halo (the halo decomposition, the default on several
        /// ranks; docs/parallel.md). The results are the same bits either way; with halos a
        /// rank's peak memory falls with the rank count (measured there).
        #[arg(long)]
        replicated: bool,
        /// Under mpirun: the halo decomposition, which is the default (kept for the scripts that
        /// name it).
        #[arg(long, conflicts_with = "replicated")]
        halo: bool,
    },
    /// Validate a scenario without running it.
    Check {
        /// Scenario file.
        file: PathBuf,
    },
    /// Print the composed pipeline of a scenario: stages, fields, kernel, equation references.
    Plan {
        /// Scenario file.
        file: PathBuf,
    },
    /// Draw PNG pictures of a run: top, side and 3D views of its snapshots and its energy history.
    Render(render::RenderArgs),
    /// Run a study (cases, sweeps) and write a Markdown and CSV table of measures, errors, energy
    /// drift, steps, pair interactions and wall time, with PNG plots (docs/accuracy-cost.md).
    Study(study::StudyArgs),
    /// Print the JSON Schema of the scenario format (schema/scenario.schema.json).
    ///
    /// An editor that reads it (Taplo, Even Better TOML) completes and checks the keys of a
    /// scenario whose first line names it: `#:schema PATH/scenario.schema.json` (docs/scenarios.md).
    Schema,
}

/// Exit code: success.
pub const EXIT_OK: u8 = 0;
/// Exit code: a run that failed (unstable, or an output that could not be written).
pub const EXIT_FAILED: u8 = 1;
/// Exit code: bad input (a scenario, study or option that cannot be used as written).
pub const EXIT_BAD_INPUT: u8 = 2;
/// Exit code: a run stopped by Ctrl-C (its checkpoint and outputs written).
pub const EXIT_INTERRUPTED: u8 = 130;

/// The `sph` command: parse `args` (the first one is the program name, as in `std::env::args_os`),
/// run the subcommand and return the exit code. Usage errors print clap's message and give 2,
/// `--help` and `--version` print and give 0, exactly as the binary does. Standard output is
/// flushed before returning.
pub fn main_with_args<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let code = match Cli::try_parse_from(args) {
        Ok(cli) => dispatch(cli.command),
        Err(e) => {
            // clap's own rendering: usage errors on stderr (exit 2), help and version on stdout (0).
            let _ = e.print();
            u8::try_from(e.exit_code()).unwrap_or(EXIT_BAD_INPUT)
        }
    };
    let _ = std::io::stdout().flush();
    code
}

fn dispatch(command: Command) -> u8 {
    match command {
        Command::Run {
            file, out, force, quiet, threads, checkpoint_every, resume, no_last_good, replicated, ..
        } => {
            let halo = !replicated;
            run::run(run::RunOptions { file, out, force, quiet, threads, checkpoint_every, resume, no_last_good, halo })
        }
        Command::Render(args) => render::render(args),
        Command::Study(args) => study::study(args),
        Command::Schema => {
            print!("{}", sph_core::scenario::schema::scenario_schema_text());
            EXIT_OK
        }
        Command::Check { file } => match load(&file) {
            Ok(sc) => {
                let n = lattice_particles(&sc);
                println!("{}: ok ({} bodies, {} particles)", file.display(), sc.bodies.len(), n);
                EXIT_OK
            }
            Err(code) => code,
        },
        Command::Plan { file } => match load(&file) {
            Ok(sc) => {
                let plan = sph_core::plan::Plan::new(&sc);
                println!("scenario: {}", sc.name);
                print!("{plan}");
                EXIT_OK
            }
            Err(code) => code,
        },
    }
}

/// Load and check a scenario, printing the error and giving exit code 2 when it is bad.
pub(crate) fn load(file: &Path) -> Result<Scenario, u8> {
    parse_scenario_file(file).map_err(|e: ConfigError| {
        eprintln!("error: {e}");
        EXIT_BAD_INPUT
    })
}

/// The number of lattice particles a scenario's bodies make.
pub(crate) fn lattice_particles(sc: &Scenario) -> usize {
    sc.bodies.iter().map(|b| b.lattice().len()).sum()
}

/// Start the global thread pool with `--threads N` (none: rayon's default). A zero count is bad
/// input (exit 2); a pool that cannot start is a failure (exit 1).
pub(crate) fn start_threads(threads: Option<usize>) -> Result<(), u8> {
    let Some(t) = threads else { return Ok(()) };
    if t == 0 {
        eprintln!("error: --threads must be at least 1");
        return Err(EXIT_BAD_INPUT);
    }
    rayon::ThreadPoolBuilder::new().num_threads(t).build_global().map_err(|e| {
        eprintln!("error: cannot start {t} threads: {e}");
        EXIT_FAILED
    })
}
