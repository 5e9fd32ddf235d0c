//! The proof graph as pictures: Graphviz DOT (text) and SVG laid out by `layout-rs` (pure Rust,
//! no system Graphviz). The main result sits at the top; root findings are filled by verdict
//! (violated red, inconsistent orange, unstated yellow), their duplicates in a lighter shade,
//! claims that rest on a finding grey; edges run from the used label to its user (premises dashed).

use std::collections::{BTreeSet, HashMap};
use std::fmt::Write as _;

use layout::backends::svg::SVGWriter;
use layout::core::base::Orientation;
use layout::core::color::Color;
use layout::core::style::{LineStyleKind, StyleAttr};
use layout::std_shapes::render::get_shape_size;
use layout::std_shapes::shapes::{Arrow, Element, LineEndKind, ShapeKind};
use layout::topo::layout::VisualGraph;

use crate::proof_graph::{EdgeKind, MAIN_RESULT};
use crate::registry::Verdict;
use crate::report::AuditReport;

/// Which nodes a picture shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// The main result and every label it rests on: its proof, with the main result at the top.
    MainProof,
    /// Every claim in the graph.
    Full,
}

/// One node as drawn.
struct Drawn<'a> {
    id: &'a str,
    verdict: Verdict,
    fill: &'static str,
    rank: Option<usize>,
}

fn fill(verdict: Verdict, is_root: bool, unsupported: bool) -> &'static str {
    match (verdict, is_root) {
        (Verdict::Violated, true) => "#ef3b2c",
        (Verdict::Inconsistent, true) => "#fd8d3c",
        (Verdict::Unstated, true) => "#fed976",
        (Verdict::Violated, false) => "#fcbba1",
        (Verdict::Inconsistent, false) => "#fdd0a2",
        (Verdict::Unstated, false) => "#ffffcc",
        _ if unsupported => "#d9d9d9",
        _ => "#ffffff",
    }
}

/// The nodes and edges of `scope`, in report order.
fn select(report: &AuditReport, scope: Scope) -> (Vec<Drawn<'_>>, Vec<(&str, &str, EdgeKind)>) {
    let g = &report.graph;
    let keep: BTreeSet<&str> = match scope {
        Scope::Full => g.nodes.iter().map(|n| n.id.as_str()).collect(),
        Scope::MainProof => {
            // Walk the edges backwards from the main result.
            let mut parents: HashMap<&str, Vec<&str>> = HashMap::new();
            for e in &g.edges {
                parents
                    .entry(e.to.as_str())
                    .or_default()
                    .push(e.from.as_str());
            }
            let mut seen = BTreeSet::from([MAIN_RESULT]);
            let mut stack = vec![MAIN_RESULT];
            while let Some(n) = stack.pop() {
                for &p in parents.get(n).map_or(&[][..], Vec::as_slice) {
                    if seen.insert(p) {
                        stack.push(p);
                    }
                }
            }
            seen
        }
    };
    let rank: HashMap<&str, usize> = report
        .root_findings
        .iter()
        .map(|r| (r.id.as_str(), r.rank))
        .collect();
    let status: HashMap<&str, &str> = report
        .claims
        .iter()
        .map(|c| (c.id.as_str(), c.support.status))
        .collect();
    let nodes = g
        .nodes
        .iter()
        .filter(|n| keep.contains(n.id.as_str()))
        .map(|n| {
            let is_root = n.root.as_deref() == Some(n.id.as_str());
            let unsupported = status.get(n.id.as_str()).is_some_and(|s| *s != "supported");
            Drawn {
                id: &n.id,
                verdict: n.verdict,
                fill: fill(n.verdict, is_root, unsupported),
                rank: rank.get(n.id.as_str()).copied(),
            }
        })
        .collect();
    let edges = g
        .edges
        .iter()
        .filter(|e| keep.contains(e.from.as_str()) && keep.contains(e.to.as_str()))
        .map(|e| (e.from.as_str(), e.to.as_str(), e.kind))
        .collect();
    (nodes, edges)
}

fn label(n: &Drawn) -> String {
    match n.rank {
        Some(r) => format!("{}\n{} (root #{r})", n.id, n.verdict.as_str()),
        None => format!("{}\n{}", n.id, n.verdict.as_str()),
    }
}

fn quote(s: &str) -> String {
    format!(
        "\"{}\"",
        s.replace('\\', "\\\\")
            .replace('"', "\\\"")
            .replace('\n', "\\n")
    )
}

/// Graphviz DOT: edges used → user, drawn bottom to top so the main result is at the top.
pub fn to_dot(report: &AuditReport, scope: Scope) -> String {
    let (nodes, edges) = select(report, scope);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "// hoverproof proof graph: {} — edges from the used label to its user; premises dashed.",
        report.thesis
    );
    let _ = writeln!(out, "digraph proof {{");
    let _ = writeln!(out, "  rankdir=BT;");
    let _ = writeln!(
        out,
        "  node [shape=box, style=filled, fontsize=10, fillcolor=\"#ffffff\"];"
    );
    for n in &nodes {
        let main = if n.id == MAIN_RESULT {
            ", penwidth=3, color=\"#08519c\""
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "  {} [label={}, fillcolor=\"{}\"{main}];",
            quote(n.id),
            quote(&label(n)),
            n.fill
        );
    }
    if nodes.iter().any(|n| n.id == MAIN_RESULT) && scope == Scope::MainProof {
        let _ = writeln!(out, "  {{ rank=max; {}; }}", quote(MAIN_RESULT));
    }
    for (from, to, kind) in &edges {
        let style = if *kind == EdgeKind::Premise {
            " [style=dashed]"
        } else {
            ""
        };
        let _ = writeln!(out, "  {} -> {}{style};", quote(from), quote(to));
    }
    let _ = writeln!(out, "}}");
    out
}

/// SVG by `layout-rs`: laid out top to bottom with the user above what it uses (the layout's
/// edges run user → used, drawn with the arrow head at the user, so arrows still point from the
/// used label to its user).
pub fn to_svg(report: &AuditReport, scope: Scope) -> String {
    let (nodes, edges) = select(report, scope);
    let dir = Orientation::TopToBottom;
    let mut vg = VisualGraph::new(dir);
    let mut handle = HashMap::new();
    let font = 12;
    for n in &nodes {
        let shape = ShapeKind::new_box(&label(n));
        let fill = Color::from_name(n.fill);
        let (line, width) = if n.id == MAIN_RESULT {
            (
                Color::from_name("#08519c").unwrap_or(Color::new(0x0000_00ff)),
                3,
            )
        } else {
            (Color::new(0x0000_00ff), 1)
        };
        let look = StyleAttr::new(line, width, fill, 0, font);
        let size = get_shape_size(dir, &shape, font, false);
        handle.insert(n.id, vg.add_node(Element::create(shape, look, dir, size)));
    }
    for (from, to, kind) in &edges {
        let style = match kind {
            EdgeKind::Uses => LineStyleKind::Normal,
            EdgeKind::Premise => LineStyleKind::Dashed,
        };
        let arrow = Arrow::new(
            LineEndKind::Arrow,
            LineEndKind::None,
            style,
            "",
            &StyleAttr::simple(),
            &None,
            &None,
        );
        vg.add_edge(arrow, handle[to], handle[from]);
    }
    let mut svg = SVGWriter::new();
    if !nodes.is_empty() {
        vg.do_it(false, false, false, &mut svg);
    }
    svg.finalize()
}
