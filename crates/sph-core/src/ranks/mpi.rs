//! The [`Exchange`] over MPI (rsmpi, the `mpi` cargo feature): the world communicator of the
//! processes `mpirun` started.

use super::Exchange;
use mpi::datatype::{Partition, PartitionMut};
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use mpi::Count;

pub use mpi::environment::Universe;

/// Start MPI (once per process; `None` when it is already started). A process started without
/// `mpirun` is a world of one rank.
pub fn initialize() -> Option<Universe> {
    mpi::initialize()
}

/// The world communicator. Holds no handle of its own (the world is a constant of the MPI
/// library), so it can move between threads; MPI must stay initialised (the [`Universe`] alive)
/// while it is used.
#[derive(Clone, Copy, Debug, Default)]
pub struct World;

fn world() -> SimpleCommunicator {
    SimpleCommunicator::world()
}

fn count(n: usize) -> Count {
    Count::try_from(n).expect("an exchange of more than 2^31 values from one rank")
}

/// MPI's counts and displacements of consecutive blocks of `counts` values.
fn counts_displs(counts: &[usize]) -> (Vec<Count>, Vec<Count>) {
    let counts: Vec<Count> = counts.iter().map(|&c| count(c)).collect();
    let displs = counts
        .iter()
        .scan(0 as Count, |acc, &c| {
            let d = *acc;
            *acc += c;
            Some(d)
        })
        .collect();
    (counts, displs)
}

impl World {
    /// Stop every rank of the run with `code` (MPI_Abort): for a rank that cannot go on, so that
    /// the others do not wait for it forever.
    pub fn abort(&self, code: i32) -> ! {
        world().abort(code)
    }

    /// Wait for every rank.
    pub fn barrier(&self) {
        world().barrier()
    }

    /// The largest `value` of all ranks, on every rank.
    pub fn max_u64(&self, value: u64) -> u64 {
        let mut out = 0u64;
        world().all_reduce_into(&value, &mut out, mpi::collective::SystemOperation::max());
        out
    }
}

impl Exchange for World {
    fn rank(&self) -> usize {
        world().rank() as usize
    }

    fn size(&self) -> usize {
        world().size() as usize
    }

    fn all_gather(&self, local: &[f64], counts: &[usize], all: &mut [f64]) {
        let (counts, displs) = counts_displs(counts);
        let mut partition = PartitionMut::new(all, &counts[..], &displs[..]);
        world().all_gather_varcount_into(local, &mut partition);
    }

    fn all_to_all(&self, send: &[f64], send_counts: &[usize], recv: &mut [f64], recv_counts: &[usize]) {
        let (sc, sd) = counts_displs(send_counts);
        let (rc, rd) = counts_displs(recv_counts);
        let out = Partition::new(send, &sc[..], &sd[..]);
        let mut into = PartitionMut::new(recv, &rc[..], &rd[..]);
        world().all_to_all_varcount_into(&out, &mut into);
    }
}
