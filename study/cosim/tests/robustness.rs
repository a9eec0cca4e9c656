//! `cosim robustness` on the packaged FMUs: `--quick` over every factor writes a table per
//! sweep, the figures and report.md with a paragraph per
//! factor run; the levels become the parameter values of each scenario; a factor the FMUs
//! do not declare is refused by name before any run; the sweeps written as sweep files
//! (`--write-sweeps`) give the study's tables under `cosim sweep`.

mod common;

use common::fmu_dir;
use cosim::robustness::factors::{self, FactorDef, LevelsDef, Rule, TargetDef};
use cosim::robustness::plan::QUICK_POINTS;
use cosim::robustness::translate::Bases;
use cosim::robustness::{RobustnessOptions, run_robustness};
use cosim_engine::ssp::load::{ParameterSetChoice, SspOptions, load};
use cosim_engine::sweep::{Level, Levels, Scale};
use std::path::Path;
use std::process::Command;

/// Every factor's key, in the table's order.
fn all_keys() -> Vec<&'static str> {
    factors::FACTORS.iter().map(|f| f.key).collect()
}

/// A table's header and rows, split on commas (no field of these tables holds one).
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text
        .lines()
        .map(|l| l.split(',').map(String::from).collect::<Vec<_>>());
    (lines.next().unwrap(), lines.collect())
}

fn field(header: &[String], row: &[String], name: &str) -> f64 {
    let j = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no {name}"));
    row[j].parse().unwrap()
}

#[test]
fn quick_writes_a_table_per_sweep_the_figures_and_a_paragraph_per_factor() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("robustness");
    let run = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["robustness", "--quick", "--quiet", "--out"])
        .arg(&out)
        .arg("--fmu-dir")
        .arg(fmu_dir())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    let scenarios = ["fixed-rigid", "fixed-spring", "fixed-spring-damper"];
    let mut runs = 0;
    for key in all_keys() {
        let def = factors::factor(key).unwrap();
        // A noise level is repeated over the noise seeds.
        let repeats = def.seeds.map_or(1, |(_, seeds)| seeds.len());
        for scenario in scenarios {
            let (header, rows) = table(&out.join(format!("{key}-{scenario}.csv")));
            assert!(header.contains(&def.column.to_owned()), "{key}: {header:?}");
            assert_eq!(rows.len(), def.quick.len() * repeats, "{key}-{scenario}");
            let levels = def
                .quick
                .iter()
                .flat_map(|l| std::iter::repeat_n(l, repeats));
            for (row, level) in rows.iter().zip(levels) {
                assert_eq!(field(&header, row, def.column), *level);
                let status = &row[header.iter().position(|h| h == "status").unwrap()];
                assert!(status == "completed" || status == "diverged", "{row:?}");
            }
            runs += rows.len();
        }
    }
    // The levels became each scenario's values: the mass error scales the plant's masses,
    // the stiffness ratio the wall's K_env (1e6 N/m), the torque limit the static need.
    let (h, rows) = table(&out.join("mass-fixed-spring-damper.csv"));
    assert_eq!(field(&h, &rows[1], "mass_error"), 0.5);
    assert_eq!(field(&h, &rows[1], "controller.model.m2"), 0.5 * 1.5);
    assert_eq!(field(&h, &rows[0], "controller.model.m1"), 1.0 * 0.5);
    let (h, rows) = table(&out.join("kenv-fixed-rigid.csv"));
    assert_eq!(field(&h, &rows[0], "controller.kEnv"), 1e5);
    let (h, rows) = table(&out.join("torque-limit-fixed-rigid.csv"));
    let need1 = field(&h, &rows[0], "robot.limits.tau1");
    assert!(need1 > 0.5 && need1 < 50.0, "{need1}");
    assert_eq!(field(&h, &rows[1], "robot.limits.tau1"), 2.0 * need1);
    // The hypercube: the same points for the three tools, every factor's columns.
    let mut points = Vec::new();
    for scenario in scenarios {
        let (h, rows) = table(&out.join(format!("lhs-{scenario}.csv")));
        assert_eq!(rows.len(), QUICK_POINTS);
        for key in all_keys() {
            assert!(
                h.contains(&factors::factor(key).unwrap().column.to_owned()),
                "{h:?}"
            );
        }
        points.push(
            rows.iter()
                .map(|r| (field(&h, r, "kenv_ratio"), field(&h, r, "mass_error")))
                .collect::<Vec<_>>(),
        );
        runs += rows.len();
    }
    assert_eq!(points[0], points[1]);
    assert_eq!(points[0], points[2]);
    // Two levels per factor and tool (the noise's over its three seeds) and four
    // hypercube points per tool: the quick study stays a test's size.
    let expected = 3 * (2 * (factors::FACTORS.len() - 1) + 2 * factors::NOISE_SEEDS.len() + 4);
    assert_eq!(runs, expected, "runs in --quick");
    // The figures: each factor against each metric, and the stability maps.
    for name in [
        "mass-fixed.svg",
        "kenv-fixed.svg",
        "wall-fixed.svg",
        "torque-limit-fixed.svg",
        "noise-fixed.svg",
        "delay-fixed.svg",
        "period-fixed.svg",
        "map-kenv-delay-fixed.svg",
        "map-kenv-period-fixed.svg",
        "map-kenv-mass-fixed.svg",
        "map-kenv-wall-fixed.svg",
    ] {
        let svg = std::fs::read_to_string(out.join("figures").join(name)).unwrap();
        // A factor's figure draws lines; a map draws a mark per hypercube point.
        let drawn = if name.starts_with("map-") {
            svg.matches("<circle").count() + svg.matches("<path").count() >= QUICK_POINTS
        } else {
            svg.contains("<polyline")
        };
        assert!(svg.starts_with("<?xml") && drawn, "{name}");
    }
    // Every figure written is readable: no text over another or off the canvas, two
    // labelled decades on every log axis (contact_report::figure_check).
    let checked = common::check_figures(&out.join("figures"));
    assert!(checked >= 11, "{checked} figures checked");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let sections: Vec<&str> = report.split("\n### ").skip(1).collect();
    assert_eq!(sections.len(), factors::FACTORS.len(), "{report}");
    for (section, key) in sections.iter().zip(all_keys()) {
        let def = factors::factor(key).unwrap();
        assert!(section.starts_with(def.title), "{section}");
        assert!(section.contains("Divergence: rigid:"), "{section}");
        assert!(
            section.contains("Normal force-error std after first contact (N): spring"),
            "{section}"
        );
        assert!(
            section.contains(&format!("(figures/{key}-fixed.svg)")),
            "{section}"
        );
    }
    assert!(report.contains("## All factors together (Latin hypercube)"));
    assert!(
        report.contains("cosim robustness --out") && !report.contains("--factors"),
        "the command is stated, every factor run"
    );
    // The fixed wall's runs last their first contact plus the rigid baseline's contact
    // time (its 1.6 s less its contact at 1.352 s), at most 1.6 s: K̂ ×10 approaches at a
    // tenth of the speed and never gets there.
    assert!(
        report.contains(
            "each run lasting from its first contact for 0.248 s (the rigid baseline's \
             contact time: its 1.6 s less its first contact at 1.35 s)"
        ) && report.contains("at most 1.6 s per run"),
        "{report}"
    );
    assert!(
        report.contains(
            "rigid: none of 2 runs diverged; 1 never reached the wall by the longest stop \
             (1.6 s), at ×10"
        ),
        "{report}"
    );
    assert!(
        report.contains("Points at which the tip reached the wall for all 3 tools: "),
        "{report}"
    );
    assert!(
        report.contains("Finding: this factor changes no run by construction (docs/model.md §4"),
        "{report}"
    );
}

/// The lines of a table without their last field (the wall time, the machine's).
fn without_wall_time(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_owned())
        .collect()
}

fn cosim(args: &[&std::ffi::OsStr]) {
    let run = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(args)
        .arg("--fmu-dir")
        .arg(fmu_dir())
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "cosim {args:?}: {}",
        String::from_utf8_lossy(&run.stderr)
    );
}

#[test]
fn the_written_sweeps_give_the_studys_tables_bit_for_bit_under_cosim_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let (out, files, tables) = (
        dir.path().join("study"),
        dir.path().join("sweeps"),
        dir.path().join("tables"),
    );
    // The mass error (five parameters, relative to the plant's values) and the torque limit
    // (relative to the baseline run's static need), alone and in the hypercube.
    let study = [
        "robustness",
        "--quick",
        "--quiet",
        "--factors",
        "mass,torque-limit",
    ];
    let study: Vec<&std::ffi::OsStr> = study.iter().map(|a| a.as_ref()).collect();
    cosim(&[&study[..], &["--out".as_ref(), out.as_os_str()]].concat());
    cosim(&[&study[..], &["--write-sweeps".as_ref(), files.as_os_str()]].concat());
    let stems = |dir: &Path, ext: &str| {
        let mut s: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|f| f.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == ext))
            .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        s.sort();
        s
    };
    let written = stems(&files, "toml");
    assert_eq!(written, stems(&out, "csv"));
    assert_eq!(written.len(), 9, "{written:?}");
    let mass = std::fs::read_to_string(files.join("mass-fixed-rigid.toml")).unwrap();
    assert_eq!(mass.matches("[[factor.set]]").count(), 5, "{mass}");
    assert!(
        mass.contains("parameter = \"controller.model.I2\"\nmap = \"relative\"\nbase = "),
        "{mass}"
    );
    for stem in &written {
        let table = tables.join(format!("{stem}.csv"));
        cosim(&[
            "sweep".as_ref(),
            files.join(format!("{stem}.toml")).as_os_str(),
            "--quiet".as_ref(),
            "--out".as_ref(),
            table.as_os_str(),
        ]);
        let study = without_wall_time(&out.join(format!("{stem}.csv")));
        assert!(study.len() >= 3, "{stem}: {study:?}");
        assert_eq!(without_wall_time(&table), study, "{stem}");
    }
    // The study resumes those tables: it runs none of their runs again (their wall times
    // stay) and writes its report from them.
    let before: Vec<String> = written
        .iter()
        .map(|stem| std::fs::read_to_string(tables.join(format!("{stem}.csv"))).unwrap())
        .collect();
    cosim(&[&study[..], &["--out".as_ref(), tables.as_os_str()]].concat());
    for (stem, before) in written.iter().zip(&before) {
        let after = std::fs::read_to_string(tables.join(format!("{stem}.csv"))).unwrap();
        assert_eq!(&after, before, "{stem}");
    }
    assert!(tables.join("report.md").is_file());
}

/// A factor whose parameter no FMU declares.
static NO_SUCH: FactorDef = FactorDef {
    key: "no-such",
    column: "no_such",
    title: "No such",
    axis: "none",
    display: factors::Display::Ratio,
    neutral: 0.0,
    by_construction: None,
    levels: LevelsDef::List(&[1.0]),
    quick: &[0.0, 1.0],
    lhs: (0.0, 1.0, Scale::Linear),
    targets: &[TargetDef {
        parameter: "robot.sensor.noSuchParameter",
        rule: Rule::Level,
    }],
    seeds: None,
};

#[test]
fn a_factor_the_fmus_do_not_declare_is_named_before_any_sweep_runs() {
    let dir = tempfile::tempdir().unwrap();
    let e = run_robustness(&RobustnessOptions {
        out: dir.path().to_owned(),
        jobs: 2,
        points: 2,
        quick: true,
        factors: vec![factors::factor("wall").unwrap(), &NO_SUCH],
        fmu_dir: fmu_dir(),
        restart: false,
        quiet: true,
    })
    .unwrap_err()
    .0;
    assert!(
        e.contains("factor 'no_such': set 'robot.sensor.noSuchParameter'")
            && e.contains("the robot FMU has no variable 'sensor.noSuchParameter'")
            && e.contains("--factors"),
        "{e}"
    );
    // Nothing ran: no table of the factor that exists either.
    let tables = std::fs::read_dir(dir.path())
        .unwrap()
        .filter(|f| {
            f.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "csv")
        })
        .count();
    assert_eq!(tables, 0);
    // An unknown key on the command line is named with the list.
    let run = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args([
            "robustness",
            "--quick",
            "--factors",
            "mass,speed",
            "--fmu-dir",
        ])
        .arg(fmu_dir())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2));
    assert!(
        stderr.contains("no factor 'speed'") && stderr.contains("torque-limit"),
        "{stderr}"
    );
}

#[test]
fn levels_become_the_scenarios_parameter_values_as_the_loaded_fmus_declare_them() {
    let loaded = load(
        &fmu_dir().join(fmu_packer::ssp::SSP_FILE),
        &SspOptions {
            parameter_set: ParameterSetChoice::Named("fixed-spring-damper".into()),
            ..SspOptions::default()
        },
    )
    .unwrap();
    let bases = Bases::of_loaded("fixed-spring-damper", &loaded);
    // The plant's values: the robot FMU's declared start, the scenario's wall.
    assert_eq!(bases.values["robot.m2"], 0.5);
    assert_eq!(bases.values["environment.wall.k"], 1e6);
    assert_eq!(bases.values["robot.tool.kind"], 2.0);
    let mass = bases
        .factor(
            factors::factor("mass").unwrap(),
            Levels::List(vec![Level::Number(0.2)]),
        )
        .unwrap();
    let value = |name: &str| {
        let t = mass.targets.iter().find(|t| t.name() == name).unwrap();
        match t.map.value(Level::Number(0.2)).unwrap() {
            Level::Number(x) => x,
            Level::Boolean(_) => panic!("a number"),
        }
    };
    assert_eq!(value("controller.model.m2"), 1.2 * bases.values["robot.m2"]);
    assert_eq!(value("controller.model.I1"), 1.2 * bases.values["robot.I1"]);
    assert_eq!(
        value("controller.model.toolMass"),
        1.2 * bases.values["robot.tool.mass"]
    );
}
