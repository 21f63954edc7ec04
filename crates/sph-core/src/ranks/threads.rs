//! Ranks as threads of one process ([`Threads`]): the exchange without MPI, so that every build
//! (`cargo test`, MPI or not) checks that a run on several ranks has the serial bits.

use super::Exchange;
use std::sync::{Arc, Barrier, Mutex};

/// What the threads of a group share: one slot per rank and a barrier.
struct Shared {
    barrier: Barrier,
    slots: Mutex<Vec<Vec<f64>>>,
    /// For [`Exchange::all_to_all`]: every rank's send counts.
    counts: Mutex<Vec<Vec<usize>>>,
}

/// One rank of a group whose ranks are threads of this process, each driving its own solver
/// ([`crate::solver::Solver::new_on_ranks`]). Every rank must take part in every exchange, as
/// with MPI: a thread that stops early leaves the others waiting.
pub struct Threads {
    rank: usize,
    size: usize,
    shared: Arc<Shared>,
}

impl Threads {
    /// The `size` ranks of a new group.
    pub fn group(size: usize) -> Vec<Threads> {
        let shared = Arc::new(Shared {
            barrier: Barrier::new(size),
            slots: Mutex::new(vec![Vec::new(); size]),
            counts: Mutex::new(vec![Vec::new(); size]),
        });
        (0..size).map(|rank| Threads { rank, size, shared: shared.clone() }).collect()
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
        self.shared.barrier.wait();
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
        self.shared.barrier.wait();
    }

    fn all_to_all(&self, send: &[f64], send_counts: &[usize], recv: &mut [f64], recv_counts: &[usize]) {
        assert_eq!(send.len(), send_counts.iter().sum::<usize>(), "rank {}: send counts disagree", self.rank);
        {
            let mut slots = self.shared.slots.lock().expect("a rank panicked");
            slots[self.rank].clear();
            slots[self.rank].extend_from_slice(send);
            self.shared.counts.lock().expect("a rank panicked")[self.rank] = send_counts.to_vec();
        }
        self.shared.barrier.wait();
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
        self.shared.barrier.wait();
    }
}
