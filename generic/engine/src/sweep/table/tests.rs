//! The table resumed: rows that are not whole are run again, a locked table is refused.

use super::*;
use crate::sweep::parse::tests::Names;
use std::path::Path;

fn sweep() -> Sweep {
    Sweep::parse(
        Path::new("s.toml"),
        "scenario = \"x\"\n[[factor]]\nname = \"a.p\"\nlevels = [1, 2, 3]",
        &Names,
    )
    .unwrap()
}

/// A whole row of run `i` as the sweep writes it.
fn row(sweep: &Sweep, design: &Design, i: usize) -> String {
    fields(
        sweep,
        &Row {
            run: design.run(i),
            metrics: vec![0.5; sweep.metrics.len()],
            triggered_at: None,
            outcome: Outcome::Completed,
            wall_seconds: 1.25,
        },
    )
    .unwrap()
    .join(",")
}

#[test]
fn rows_cut_emptied_or_unparsable_are_run_again_and_the_cut_line_dropped() {
    let s = sweep();
    let design = Design::new(&s).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    let header = header(&s).join(",");
    let whole = row(&s, &design, 0);
    // Run 1 cut just after its last comma (an empty wall time), run 2 with a status
    // that is not one, and a last line cut mid-field.
    let cut = row(&s, &design, 1);
    let cut = &cut[..cut.rfind(',').unwrap() + 1];
    let bad_status = row(&s, &design, 2).replace("completed", "complet");
    let text = format!("{header}\n{whole}\n{cut}\n{bad_status}\n{}", &whole[..5]);
    std::fs::write(&path, &text).unwrap();
    let table = TableFile::open(&path, &s, &design, false).unwrap();
    assert!(table.has(0));
    assert!(!table.has(1) && !table.has(2));
    // The cut last line is gone, so the next row starts on a line of its own.
    assert!(std::fs::read_to_string(&path).unwrap().ends_with('\n'));
    let mut table = table;
    table
        .push_fields(
            1,
            row(&s, &design, 1).split(',').map(String::from).collect(),
        )
        .unwrap();
    table
        .push_fields(
            2,
            row(&s, &design, 2).split(',').map(String::from).collect(),
        )
        .unwrap();
    assert_eq!(table.finish().unwrap(), 3);
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().count(), 4, "{text}");
    assert!(!text.contains("complet,") || text.matches("completed").count() == 3);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "nothing left beside it"
    );
}

#[test]
fn a_table_another_sweep_holds_is_refused() {
    let s = sweep();
    let design = Design::new(&s).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.csv");
    let first = TableFile::open(&path, &s, &design, false).unwrap();
    let e = TableFile::open(&path, &s, &design, false).err().unwrap();
    assert!(e.0.contains("another sweep is writing this table"), "{e}");
    drop(first);
    TableFile::open(&path, &s, &design, false).unwrap();
}

#[test]
fn standard_output_is_no_table() {
    let s = sweep();
    let design = Design::new(&s).unwrap();
    let e = TableFile::open(Path::new("-"), &s, &design, false)
        .err()
        .unwrap();
    assert!(e.0.contains("must be a file"), "{e}");
}
