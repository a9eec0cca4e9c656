//! `documentation/index.html` of an FMU: what the model is, its equations, its variables.

use crate::real_text::format_real;
use crate::variables::{Start, Variable};
use crate::{Model, ModelInfo};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn start_text(v: &Variable) -> String {
    if !v.has_start() {
        return "—".to_owned();
    }
    match v.start {
        Start::Real(x) => format_real(x),
        Start::Integer(x) => x.to_string(),
        Start::Boolean(x) => x.to_string(),
    }
}

fn bound(x: Option<f64>) -> String {
    x.map(format_real).unwrap_or_default()
}

/// The page for model `M`, generated from the same declaration as its XML.
pub fn index_html<M: Model>() -> String {
    page(&M::INFO, &M::variables(), M::equations_html())
}

fn page(info: &ModelInfo, variables: &[Variable], equations: &str) -> String {
    let mut rows = String::new();
    for v in variables {
        let mut description = escape(&v.full_description());
        match v.dependencies {
            Some(inputs) if !inputs.is_empty() => description.push_str(&format!(
                "<br><small>direct feedthrough from: {}</small>",
                escape(&inputs.join(", "))
            )),
            None if v.causality == crate::Causality::Output => {
                description.push_str("<br><small>direct feedthrough from: every input</small>")
            }
            _ => {}
        }
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.value_reference,
            v.var_type.as_str(),
            v.causality.as_str(),
            v.variability.as_str(),
            escape(v.unit.unwrap_or("")),
            start_text(v),
            if v.min_exclusive {
                format!("&gt; {}", bound(v.min))
            } else {
                bound(v.min)
            },
            bound(v.max),
            description
        ));
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{name}</title>
<style>
body {{ font-family: sans-serif; max-width: 70em; margin: 2em auto; line-height: 1.4; }}
table {{ border-collapse: collapse; font-size: 90%; }}
td, th {{ border: 1px solid #ccc; padding: 0.2em 0.5em; vertical-align: top; }}
th {{ background: #eee; }}
pre {{ background: #f6f6f6; padding: 0.5em; }}
</style>
</head>
<body>
<h1>{name} <small>(<code>{identifier}</code>)</small></h1>
<p>{description}</p>
<p>FMI 2.0 Co-Simulation. Default experiment: 0 to {stop} s, step {step} s.
Value references are per type (Real, Integer, Boolean), as listed below.</p>
<h2>Model</h2>
{equations}
<h2>Variables</h2>
<table>
<tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>
{rows}</table>
</body>
</html>
"#,
        name = escape(info.model_name),
        identifier = escape(info.model_identifier),
        description = escape(info.description),
        stop = format_real(info.default_stop_time),
        step = format_real(info.default_step_size),
    )
}
