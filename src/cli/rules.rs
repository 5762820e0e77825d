//! `fbs rules` and `fbs explain CODE`.

use clap::{Args, ValueEnum};

use super::Exit;
use crate::catalogue::{self, docs, unimplemented};
use crate::diag::suggest;

/// How `rules` and `explain` print.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DocFormat {
    Text,
    Json,
}

#[derive(Debug, Args)]
pub struct RulesArgs {
    /// Output format
    #[arg(long, value_enum, default_value = "text")]
    format: DocFormat,
}

#[derive(Debug, Args)]
pub struct ExplainArgs {
    /// A rule code, e.g. `EN1990-A2-VERT` (see `fbs rules`), or a model fbs does not
    /// implement (`ISO 10137`, `NA.2.44.6`, `lateral`), to learn why
    #[arg(value_name = "CODE")]
    code: String,
    /// Output format
    #[arg(long, value_enum, default_value = "text")]
    format: DocFormat,
}

pub fn rules(args: &RulesArgs) -> Exit {
    match args.format {
        DocFormat::Text => print!("{}", docs::table()),
        DocFormat::Json => print!("{}", docs::table_json()),
    }
    Exit::Ok
}

pub fn explain(args: &ExplainArgs) -> Exit {
    let found = catalogue::RULES
        .iter()
        .find(|r| r.code.eq_ignore_ascii_case(&args.code));
    if let (None, Some(model)) = (found, unimplemented::find(&args.code)) {
        match args.format {
            DocFormat::Text => print!("{}", docs::explain_unimplemented(model)),
            DocFormat::Json => print!("{}", docs::explain_unimplemented_json(model)),
        }
        return Exit::Ok;
    }
    let Some(rule) = found else {
        let codes = catalogue::RULES.iter().map(|r| r.code);
        let hint = match suggest(&args.code, codes) {
            Some(code) => format!("did you mean `{code}`?"),
            None => "`fbs rules` lists every rule code".into(),
        };
        eprintln!(
            "error: no rule has the code `{}`\n  help: {hint}",
            args.code
        );
        return Exit::Invalid;
    };
    match args.format {
        DocFormat::Text => print!("{}", docs::explain(rule)),
        DocFormat::Json => print!("{}", docs::explain_json(rule)),
    }
    Exit::Ok
}
