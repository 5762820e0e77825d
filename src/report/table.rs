//! Aligned plain-text tables: text columns left, number columns right.

/// How a column aligns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    Left,
    Right,
}

/// A table of cells with a header row.
#[derive(Debug, Clone)]
pub struct Table {
    columns: Vec<(String, Align)>,
    rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(columns: impl IntoIterator<Item = (String, Align)>) -> Table {
        Table {
            columns: columns.into_iter().collect(),
            rows: Vec::new(),
        }
    }

    /// Adds a row; missing trailing cells are blank.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// The table's lines, each indented by `indent` spaces, with two spaces between columns
    /// and no trailing blanks.
    pub fn render(&self, indent: usize) -> String {
        let n = self.columns.len();
        let width = |i: usize| {
            let cells = self.rows.iter().filter_map(|r| r.get(i));
            cells
                .map(|c| c.chars().count())
                .chain([self.columns[i].0.chars().count()])
                .max()
                .unwrap_or(0)
        };
        let widths: Vec<usize> = (0..n).map(width).collect();
        let header: Vec<String> = self.columns.iter().map(|(h, _)| h.clone()).collect();
        let mut out = String::new();
        for cells in std::iter::once(&header).chain(&self.rows) {
            let mut line = " ".repeat(indent);
            for (i, (w, (_, align))) in widths.iter().zip(&self.columns).enumerate() {
                let cell = cells.get(i).map_or("", String::as_str);
                let pad = w - cell.chars().count();
                if i > 0 {
                    line.push_str("  ");
                }
                match align {
                    Align::Left => {
                        line.push_str(cell);
                        line.push_str(&" ".repeat(pad));
                    }
                    Align::Right => {
                        line.push_str(&" ".repeat(pad));
                        line.push_str(cell);
                    }
                }
            }
            out.push_str(line.trim_end());
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_align_by_content_width() {
        let mut t = Table::new([("case".into(), Align::Left), ("C".into(), Align::Right)]);
        t.row(vec!["subject_50".into(), "0.0405".into()]);
        t.row(vec!["".into(), "1.2".into()]);
        assert_eq!(
            t.render(2),
            "  case             C\n  subject_50  0.0405\n                 1.2\n"
        );
    }
}
