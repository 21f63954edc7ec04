//! Ranks as threads of one process ([`Threads`]): the exchange without MPI, so that every build
//! (`cargo test`, MPI or not) checks that a run on several ranks has the serial bits.

use super::Exchange;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};

/// A barrier that a rank breaks when it stops by panicking: the ranks waiting at it, or
/// arriving later, panic too, naming it, instead of waiting for it forever (what `mpirun` does
/// when a process dies).
struct Gate {
    size: usize,
    state: Mutex<GateState>,
    woken: Condvar,
}

#[derive(Default)]
struct GateState {
    arrived: usize,
    generation: u64,
    broken: Option<usize>,
}

impl Gate {
    fn lock(&self) -> MutexGuard<'_, GateState> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Wait until every rank has arrived.
    fn wait(&self, rank: usize) {
        let mut s = self.lock();
        let generation = s.generation;
        s.arrived += 1;
        if s.arrived == self.size {
            (s.arrived, s.generation) = (0, generation + 1);
            self.woken.notify_all();
        }
        while s.generation == generation && s.broken.is_none() {
            s = self.woken.wait(s).unwrap_or_else(|e| e.into_inner());
        }
        if let Some(r) = s.broken.filter(|_| s.generation == generation) {
            drop(s);
            panic!("rank {rank}: rank {r} stopped (it panicked), so the ranks cannot go on");
        }
    }

    /// Rank `rank` stopped: wake every rank waiting.
    fn break_for(&self, rank: usize) {
        self.lock().broken.get_or_insert(rank);
        self.woken.notify_all();
    }
}

/// What the threads of a group share: one slot per rank and a barrier.
struct Shared {
    barrier: Gate,
    slots: Mutex<Vec<Vec<f64>>>,
    /// For [`Exchange::all_to_all`]: every rank's send counts.
    counts: Mutex<Vec<Vec<usize>>>,
}

/// One rank of a group whose ranks are threads of this process, each driving its own solver
/// ([`crate::solver::Solver::new_on_ranks`]). Every rank must take part in every exchange, as
/// with MPI: a thread that returns early leaves the others waiting; one that panics (dropping
/// its rank while it unwinds) makes the others panic at their next exchange.
pub struct Threads {
    rank: usize,
    size: usize,
    shared: Arc<Shared>,
}

impl Threads {
    /// The `size` ranks of a new group.
    pub fn group(size: usize) -> Vec<Threads> {
        let shared = Arc::new(Shared {
            barrier: Gate { size, state: Mutex::default(), woken: Condvar::new() },
            slots: Mutex::new(vec![Vec::new(); size]),
            counts: Mutex::new(vec![Vec::new(); size]),
        });
        (0..size).map(|rank| Threads { rank, size, shared: shared.clone() }).collect()
    }
}

impl Drop for Threads {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.shared.barrier.break_for(self.rank);
        }
    }
}

impl Exchange for Threads {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.size
    }

    fn all_gather(&self, local: &[f64], counts: &[usize], all: &mut [f64]) {
        assert_eq!(local.len(), counts[self.rank], "rank {}: counts disagree with its rows", self.rank);
        {
            let mut slots = self.shared.slots.lock().expect("a rank panicked");
            slots[self.rank].clear();
            slots[self.rank].extend_from_slice(local);
        }
        self.shared.barrier.wait(self.rank);
        {
            let slots = self.shared.slots.lock().expect("a rank panicked");
            let mut at = 0;
            for (r, s) in slots.iter().enumerate() {
                assert_eq!(s.len(), counts[r], "rank {r} sent {} values, {} expected", s.len(), counts[r]);
                all[at..at + s.len()].copy_from_slice(s);
                at += s.len();
            }
        }
        // Nobody writes its slot again before everybody has read them.
        self.shared.barrier.wait(self.rank);
    }

    fn all_to_all(&self, send: &[f64], send_counts: &[usize], recv: &mut [f64], recv_counts: &[usize]) {
        assert_eq!(send.len(), send_counts.iter().sum::<usize>(), "rank {}: send counts disagree", self.rank);
        {
            let mut slots = self.shared.slots.lock().expect("a rank panicked");
            slots[self.rank].clear();
            slots[self.rank].extend_from_slice(send);
            self.shared.counts.lock().expect("a rank panicked")[self.rank] = send_counts.to_vec();
        }
        self.shared.barrier.wait(self.rank);
        {
            let slots = self.shared.slots.lock().expect("a rank panicked");
            let counts = self.shared.counts.lock().expect("a rank panicked");
            let mut at = 0;
            for (q, s) in slots.iter().enumerate() {
                let start: usize = counts[q][..self.rank].iter().sum();
                let c = counts[q][self.rank];
                assert_eq!(
                    c, recv_counts[q],
                    "rank {q} sent {c} values to rank {}, {} expected",
                    self.rank, recv_counts[q]
                );
                recv[at..at + c].copy_from_slice(&s[start..start + c]);
                at += c;
            }
        }
        self.shared.barrier.wait(self.rank);
    }
}

#[cfg(test)]
mod tests {
    use super::{Exchange, Threads};

    /// A rank that panics before an exchange stops the others there with a message naming it,
    /// instead of leaving them waiting; without a panic the exchange completes.
    #[test]
    fn a_rank_that_panics_stops_the_others_instead_of_leaving_them_waiting() {
        let outcomes: Vec<Result<Vec<f64>, String>> = std::thread::scope(|scope| {
            let runs: Vec<_> = (Threads::group(3).into_iter())
                .map(|ex| {
                    scope.spawn(move || {
                        let mut all = vec![0.0; 3];
                        ex.all_gather(&[ex.rank() as f64], &[1, 1, 1], &mut all);
                        assert!(ex.rank() != 2, "rank 2 fails on purpose");
                        ex.all_gather(&[ex.rank() as f64], &[1, 1, 1], &mut all);
                        all
                    })
                })
                .collect();
            let message = |e: Box<dyn std::any::Any + Send>| {
                e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
            };
            runs.into_iter().map(|r| r.join().map_err(|e| message(e).unwrap_or_default())).collect()
        });
        assert!(outcomes[2].as_ref().is_err_and(|m| m.contains("on purpose")), "{:?}", outcomes[2]);
        for (rank, o) in outcomes[..2].iter().enumerate() {
            let m = o.as_ref().expect_err("a rank went on without rank 2");
            assert!(m.contains(&format!("rank {rank}: rank 2 stopped")), "rank {rank}: {m}");
        }
        let whole: Vec<Vec<f64>> = std::thread::scope(|scope| {
            let runs: Vec<_> = (Threads::group(2).into_iter())
                .map(|ex| {
                    scope.spawn(move || {
                        let mut all = vec![0.0; 2];
                        ex.all_gather(&[ex.rank() as f64 + 0.5], &[1, 1], &mut all);
                        all
                    })
                })
                .collect();
            runs.into_iter().map(|r| r.join().expect("rank")).collect()
        });
        assert_eq!(whole, vec![vec![0.5, 1.5]; 2]);
    }
}
