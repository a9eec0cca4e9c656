//! `fmu-packer [--out DIR] [--no-build] [--binary MODEL:PLATFORM=PATH]...`
//!
//! Builds the release libraries and writes one `.fmu` per model into DIR (default `dist`).
//!
//! `fmu-packer --print-cross-build TRIPLE` prints how to build the libraries for another
//! target instead (`fmu_packer::cross_build_plan`; `study/packer/cross/win64.sh` reads it).

use fmu_packer::{ExtraBinary, Libraries, PackOptions, cross_build_plan, package, workspace_root};
use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut options = PackOptions {
        out_dir: workspace_root().join("dist"),
        // Built beside the packer itself, so cargo reuses the rlibs its build left.
        libraries: Libraries::Build {
            beside: Some(env!("CARGO_PKG_NAME")),
        },
        extra_binaries: Vec::new(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let result = match arg.as_str() {
            "--out" => args
                .next()
                .map(|d| options.out_dir = PathBuf::from(d))
                .ok_or("--out needs a directory".to_owned()),
            "--no-build" => {
                options.libraries = Libraries::Released;
                Ok(())
            }
            "--binary" => match args.next().map(|s| s.parse::<ExtraBinary>()) {
                Some(Ok(extra)) => {
                    options.extra_binaries.push(extra);
                    Ok(())
                }
                Some(Err(e)) => Err(e.to_string()),
                None => Err("--binary needs MODEL:PLATFORM=PATH".to_owned()),
            },
            "--print-cross-build" => match args.next().map(|t| cross_build_plan(&t)) {
                Some(Ok(plan)) => {
                    print!("{plan}");
                    return ExitCode::SUCCESS;
                }
                Some(Err(e)) => Err(e.to_string()),
                None => Err("--print-cross-build needs a target triple".to_owned()),
            },
            "-h" | "--help" => {
                println!(
                    "usage: fmu-packer [--out DIR] [--no-build] [--binary MODEL:PLATFORM=PATH]...\n       fmu-packer --print-cross-build TRIPLE   (the cargo arguments and libraries of a cross build)"
                );
                return ExitCode::SUCCESS;
            }
            other => Err(format!("unknown argument '{other}' (see --help)")),
        };
        if let Err(message) = result {
            eprintln!("fmu-packer: {message}");
            return ExitCode::from(2);
        }
    }
    match package(&options) {
        Ok(paths) => {
            for path in paths {
                println!("{}", path.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-packer: {e}");
            ExitCode::FAILURE
        }
    }
}
