//! A worker process that dies of a signal costs the answer of its run, its folder is
//! removed, and a new worker takes the next run. The worker here is a shell script that
//! speaks the protocol, so the test needs no FMU.

use super::{WorkerProcess, WorkerProgram};
use std::path::Path;

fn shell(script: &str) -> WorkerProgram {
    WorkerProgram {
        program: "/bin/sh".into(),
        args: vec!["-c".into(), script.into()],
    }
}

#[test]
fn a_worker_that_dies_of_a_signal_costs_its_run_and_a_new_one_takes_the_next() {
    // Answers each run with its index and its TMPDIR, after a line of an FMU's noise;
    // dies of SIGSEGV at run 1.
    let program = shell(
        "while read i; do if [ \"$i\" = 1 ]; then kill -SEGV $$; fi; \
         echo noise; echo \"cosim-sweep-row:$i,$TMPDIR\"; done",
    );
    let mut worker = WorkerProcess::new(&program);
    let first = worker.ask(0).unwrap();
    let (index, folder) = first.split_once(',').unwrap();
    assert_eq!(index, "0");
    assert!(Path::new(folder).is_dir());
    let e = worker.ask(1).unwrap_err();
    assert!(e.contains("died of SIGSEGV"), "{e}");
    assert!(
        !Path::new(folder).exists(),
        "the dead worker's folder is left"
    );
    let next = worker.ask(2).unwrap();
    assert!(next.starts_with("2,") && !next.ends_with(folder), "{next}");
}
