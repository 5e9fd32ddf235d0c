//! The proof graph, computed at run time: nodes are registry claims, edges "used label → user"
//! (`uses`) and "premise → claim" (`premises`) from the declarative table
//! (`registry/proof_graph.toml`). From the graph and the verdicts of one audit it computes, for
//! every claim, its *support* (does every step it rests on stand?), and for every finding the
//! claims downstream of it; findings are grouped into root findings (a duplicate declared with
//! `same_finding_as` is counted once, under its root) and ranked by how much of the main result
//! (Prop 6.1) they break.

use std::collections::{BTreeSet, HashMap};

use petgraph::Direction;
use petgraph::algo::{is_cyclic_directed, toposort};
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::{Bfs, EdgeRef, Reversed};
use serde::Serialize;

use crate::registry::{DependencyTable, Verdict};

/// The thesis's main result: the top of the graph, and what findings are ranked against.
pub const MAIN_RESULT: &str = "Prop 6.1";

/// Why an edge exists.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EdgeKind {
    /// The user's derivation rests on the used label.
    Uses,
    /// The thesis states the source as a premise of the target.
    Premise,
}

/// A finding: a verdict that says the thesis is wrong, inconsistent or incomplete at this label.
pub fn is_finding(v: Verdict) -> bool {
    matches!(
        v,
        Verdict::Violated | Verdict::Inconsistent | Verdict::Unstated | Verdict::Undischarged
    )
}

/// The graph over the registry ids.
#[derive(Clone, Debug)]
pub struct ProofGraph {
    /// Node weight: the label; edge weight: the kind.
    pub graph: DiGraph<String, EdgeKind>,
    index: HashMap<String, NodeIndex>,
    /// Labels the table names that are not registry ids: (label, where it is named).
    pub unknown_labels: Vec<(String, String)>,
    /// Labels that have a row in the table.
    pub declared: BTreeSet<String>,
    /// `same_finding_as` of each label that declares one.
    pub same_finding_as: HashMap<String, String>,
    /// Per node: a derivation step (its `verified` says the step follows, not that its
    /// conclusion holds, so it does not stop the spread of a finding upstream of it).
    pub derivation_step: Vec<bool>,
}

impl ProofGraph {
    /// One node per registry id (in registry order), the edges of `table`. A label of the table
    /// that is not an id is not added; it is listed in `unknown_labels`.
    pub fn build(ids: &[&str], table: &DependencyTable) -> ProofGraph {
        let mut graph = DiGraph::new();
        let mut index = HashMap::new();
        for id in ids {
            index.insert((*id).to_string(), graph.add_node((*id).to_string()));
        }
        let mut unknown = Vec::new();
        let mut same = HashMap::new();
        for (label, deps) in table {
            // An unknown key is listed, and so is every unknown label it names.
            let to = index.get(label).copied();
            if to.is_none() {
                unknown.push((label.clone(), "table key".into()));
            }
            for (list, kind) in [
                (&deps.uses, EdgeKind::Uses),
                (&deps.premises, EdgeKind::Premise),
            ] {
                for used in list {
                    match (index.get(used), to) {
                        (Some(&from), Some(to)) => {
                            graph.update_edge(from, to, kind);
                        }
                        (Some(_), None) => {}
                        (None, _) => unknown.push((used.clone(), format!("{kind:?} of {label}"))),
                    }
                }
            }
            if let Some(root) = &deps.same_finding_as {
                if index.contains_key(root) {
                    same.insert(label.clone(), root.clone());
                } else {
                    unknown.push((root.clone(), format!("same_finding_as of {label}")));
                }
            }
        }
        ProofGraph {
            graph,
            index,
            unknown_labels: unknown,
            declared: table.keys().cloned().collect(),
            same_finding_as: same,
            derivation_step: vec![false; ids.len()],
        }
    }

    /// Marks the derivation steps (registry order), see [`ProofGraph::derivation_step`].
    pub fn with_derivation_steps(mut self, steps: Vec<bool>) -> Self {
        if steps.len() == self.graph.node_count() {
            self.derivation_step = steps;
        }
        self
    }

    /// The node of a label.
    pub fn node(&self, label: &str) -> Option<NodeIndex> {
        self.index.get(label).copied()
    }

    /// True when the graph has a cycle (a derivation that rests on itself).
    pub fn is_cyclic(&self) -> bool {
        is_cyclic_directed(&self.graph)
    }

    /// The direct parents of `n` over edges of `kind`.
    fn parents(&self, n: NodeIndex, kind: EdgeKind) -> impl Iterator<Item = NodeIndex> + '_ {
        self.graph
            .edges_directed(n, Direction::Incoming)
            .filter(move |e| *e.weight() == kind)
            .map(|e| e.source())
    }

    /// Every label reachable from `label` along edges (its downstream claims), `label` excluded.
    pub fn downstream(&self, label: &str) -> BTreeSet<NodeIndex> {
        self.reach(label, false)
    }

    /// Every label `label` rests on, transitively (uses and premises), `label` excluded.
    pub fn upstream(&self, label: &str) -> BTreeSet<NodeIndex> {
        self.reach(label, true)
    }

    fn reach(&self, label: &str, reversed: bool) -> BTreeSet<NodeIndex> {
        let Some(start) = self.node(label) else {
            return BTreeSet::new();
        };
        let mut out = BTreeSet::new();
        if reversed {
            let g = Reversed(&self.graph);
            let mut bfs = Bfs::new(g, start);
            while let Some(n) = bfs.next(g) {
                out.insert(n);
            }
        } else {
            let mut bfs = Bfs::new(&self.graph, start);
            while let Some(n) = bfs.next(&self.graph) {
                out.insert(n);
            }
        }
        out.remove(&start);
        out
    }

    /// The label of a node.
    pub fn label(&self, n: NodeIndex) -> &str {
        &self.graph[n]
    }
}

/// Whether every step a claim rests on stands.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Support {
    /// `supported` (every step stands), `unsupported` (a step it uses is a finding or rests on
    /// one), `conditional` (the steps stand, but a premise it needs is itself a finding), or
    /// `not_in_graph` (the table declares nothing for this claim).
    pub status: &'static str,
    /// Root findings among the steps it uses, transitively.
    pub unsupported_by: Vec<String>,
    /// Root findings among its premises (and the premises of the steps it uses).
    pub premises_not_discharged: Vec<String>,
    /// Steps it uses (transitively) that were not checked.
    pub unchecked: Vec<String>,
}

/// One root finding with everything it breaks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RootFinding {
    /// 1 = breaks the most of the main result.
    pub rank: usize,
    /// The root label.
    pub id: String,
    /// Its verdict.
    pub verdict: Verdict,
    /// Other findings declared to be the same finding (counted once, here).
    pub duplicates: Vec<String>,
    /// True when Prop 6.1 is downstream of (or is) this finding.
    pub breaks_main_result: bool,
    /// Number of claims downstream of the finding (its duplicates excluded).
    pub downstream_count: usize,
    /// Those claims, in registry order.
    pub downstream: Vec<String>,
}

/// Support of every claim and the ranked root findings of one audit.
#[derive(Clone, Debug, PartialEq)]
pub struct GraphAnalysis {
    /// Per claim, in registry order.
    pub support: Vec<Support>,
    /// The root of each finding's group (by node), for findings only.
    pub root_of: HashMap<NodeIndex, NodeIndex>,
    /// Ranked.
    pub root_findings: Vec<RootFinding>,
    /// Number of claims with a finding verdict (duplicates included).
    pub findings_total: usize,
}

impl ProofGraph {
    /// Follows `same_finding_as` to the declared group key (guarding against a cycle).
    fn group_key(&self, label: &str) -> String {
        let mut cur = label.to_string();
        for _ in 0..self.index.len() {
            match self.same_finding_as.get(&cur) {
                Some(next) if next != &cur => cur = next.clone(),
                _ => break,
            }
        }
        cur
    }

    /// Support and root findings for the verdicts of one audit (`verdicts[i]` is the verdict of
    /// node i, registry order).
    pub fn analyse(&self, verdicts: &[Verdict]) -> GraphAnalysis {
        let n = self.graph.node_count();
        let finding = |i: NodeIndex| verdicts.get(i.index()).copied().is_some_and(is_finding);
        // Groups: the representative is the declared root if it is a finding, else the first
        // finding of the group in registry order. One finding, one root, counted once.
        let mut groups: std::collections::BTreeMap<String, Vec<NodeIndex>> = Default::default();
        for i in self.graph.node_indices().filter(|&i| finding(i)) {
            groups
                .entry(self.group_key(self.label(i)))
                .or_default()
                .push(i);
        }
        let mut root_of = HashMap::new();
        for (key, members) in &groups {
            let rep = self.node(key).filter(|&k| finding(k)).unwrap_or(members[0]);
            for &m in members {
                root_of.insert(m, rep);
            }
        }
        let support = self.support_all(verdicts, &root_of);
        let findings_total = root_of.len();
        let mut roots: Vec<RootFinding> = Vec::new();
        let main = self.node(MAIN_RESULT);
        for members in groups.values() {
            let rep = root_of[&members[0]];
            let root_label = self.label(rep);
            // Downstream: the claims whose support names this root (so a verified claim in
            // between, which stands on its own evidence, stops the spread).
            let down: BTreeSet<NodeIndex> = self
                .graph
                .node_indices()
                .filter(|i| !members.contains(i))
                .filter(|i| {
                    let s = &support[i.index()];
                    s.unsupported_by
                        .iter()
                        .chain(&s.premises_not_discharged)
                        .any(|r| r == root_label)
                })
                .collect();
            let breaks = main.is_some_and(|p| down.contains(&p) || members.contains(&p));
            roots.push(RootFinding {
                rank: 0,
                id: root_label.to_string(),
                verdict: verdicts[rep.index()],
                duplicates: members
                    .iter()
                    .filter(|&&m| m != rep)
                    .map(|&m| self.label(m).to_string())
                    .collect(),
                breaks_main_result: breaks,
                downstream_count: down.len(),
                downstream: down.iter().map(|&d| self.label(d).to_string()).collect(),
            });
        }
        let order = |r: &RootFinding| self.node(&r.id).map_or(n, |i| i.index());
        roots.sort_by(|a, b| {
            b.breaks_main_result
                .cmp(&a.breaks_main_result)
                .then(b.downstream_count.cmp(&a.downstream_count))
                .then(order(a).cmp(&order(b)))
        });
        for (k, r) in roots.iter_mut().enumerate() {
            r.rank = k + 1;
        }
        GraphAnalysis {
            support,
            root_of,
            root_findings: roots,
            findings_total,
        }
    }

    /// Support of every node, in one pass in topological order (a cyclic graph gets
    /// `not_in_graph` everywhere; the tests forbid cycles).
    fn support_all(
        &self,
        verdicts: &[Verdict],
        root_of: &HashMap<NodeIndex, NodeIndex>,
    ) -> Vec<Support> {
        let n = self.graph.node_count();
        let empty = || Support {
            status: "not_in_graph",
            unsupported_by: vec![],
            premises_not_discharged: vec![],
            unchecked: vec![],
        };
        let Ok(order) = toposort(&self.graph, None) else {
            return (0..n).map(|_| empty()).collect();
        };
        // broken[i]: roots among what i uses (transitively); cond[i]: roots among its premises.
        let mut broken: Vec<BTreeSet<NodeIndex>> = vec![BTreeSet::new(); n];
        let mut cond: Vec<BTreeSet<NodeIndex>> = vec![BTreeSet::new(); n];
        let mut unchecked: Vec<BTreeSet<NodeIndex>> = vec![BTreeSet::new(); n];
        // A claim we verified with proof-grade evidence stands on its own (unless it is only a
        // derivation step): a defect in the thesis's derivation of it does not spread past it.
        let stands_alone = |p: NodeIndex| {
            verdicts.get(p.index()) == Some(&Verdict::Verified)
                && !self
                    .derivation_step
                    .get(p.index())
                    .copied()
                    .unwrap_or(false)
        };
        for &x in &order {
            let (mut b, mut c, mut u) = (BTreeSet::new(), BTreeSet::new(), BTreeSet::new());
            for p in self.parents(x, EdgeKind::Uses) {
                if let Some(r) = root_of.get(&p) {
                    b.insert(*r);
                }
                if verdicts.get(p.index()) == Some(&Verdict::NotChecked) {
                    u.insert(p);
                }
                // A step we verified (proof-grade) stands on its own evidence: a defect in the
                // thesis's derivation of it does not propagate past it.
                if !stands_alone(p) {
                    b.extend(broken[p.index()].iter().copied());
                    c.extend(cond[p.index()].iter().copied());
                    u.extend(unchecked[p.index()].iter().copied());
                }
            }
            for p in self.parents(x, EdgeKind::Premise) {
                if let Some(r) = root_of.get(&p) {
                    c.insert(*r);
                }
                if !stands_alone(p) {
                    c.extend(broken[p.index()].iter().copied());
                    c.extend(cond[p.index()].iter().copied());
                }
            }
            broken[x.index()] = b;
            cond[x.index()] = c;
            unchecked[x.index()] = u;
        }
        let names = |s: &BTreeSet<NodeIndex>| -> Vec<String> {
            s.iter().map(|&i| self.label(i).to_string()).collect()
        };
        self.graph
            .node_indices()
            .map(|i| {
                let declared = self.declared.contains(self.label(i));
                let (b, c) = (&broken[i.index()], &cond[i.index()]);
                let status = if !declared
                    && self.graph.edges_directed(i, Direction::Incoming).count() == 0
                {
                    "not_in_graph"
                } else if !b.is_empty() {
                    "unsupported"
                } else if !c.is_empty() {
                    "conditional"
                } else {
                    "supported"
                };
                Support {
                    status,
                    unsupported_by: names(b),
                    premises_not_discharged: names(c),
                    unchecked: names(&unchecked[i.index()]),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry::parse_table;

    const TOY: &str = r#"
        ["a"]
        ["b"]
        uses = ["a"]
        ["c"]
        uses = ["b"]
        ["d"]
        premises = ["a"]
        ["e"]
        uses = ["a"]
        same_finding_as = "a"
        ["main"]
        uses = ["c", "d"]
    "#;

    fn toy() -> ProofGraph {
        ProofGraph::build(
            &["a", "b", "c", "d", "e", "main"],
            &parse_table(TOY).unwrap(),
        )
    }

    /// Downstream and upstream are the transitive closures along uses and premises, the label itself
    /// excluded: in the toy graph a ← b ← c ← main and a ← d ← main, a ← e.
    #[test]
    fn downstream_and_upstream_are_the_transitive_closures() {
        let g = toy();
        let names = |s: BTreeSet<NodeIndex>| {
            s.into_iter()
                .map(|n| g.label(n).to_string())
                .collect::<Vec<_>>()
        };
        assert_eq!(names(g.downstream("a")), ["b", "c", "d", "e", "main"]);
        assert_eq!(names(g.downstream("c")), ["main"]);
        assert!(g.downstream("main").is_empty());
        assert_eq!(names(g.upstream("main")), ["a", "b", "c", "d"]);
        assert!(g.upstream("a").is_empty());
    }

    #[test]
    fn a_planted_violation_makes_its_downstream_unsupported() {
        let g = toy();
        let ok = vec![Verdict::HoldsOnSamples; 6];
        let a = g.analyse(&ok);
        assert!(
            a.support.iter().all(|s| s.status == "supported"),
            "{:?}",
            a.support
        );
        assert!(a.root_findings.is_empty());
        // Negative control: a violated at the bottom.
        let mut bad = ok.clone();
        bad[0] = Verdict::Violated;
        let a = g.analyse(&bad);
        assert_eq!(a.support[1].status, "unsupported");
        assert_eq!(a.support[2].unsupported_by, vec!["a".to_string()]);
        assert_eq!(a.support[3].status, "conditional", "a is a premise of d");
        assert_eq!(a.support[3].premises_not_discharged, vec!["a".to_string()]);
        assert_eq!(a.support[5].status, "unsupported");
        assert_eq!(a.root_findings[0].downstream_count, 5, "b, c, d, e, main");
        // A verified step stands on its own evidence: b verified stops the spread to c.
        bad[1] = Verdict::Verified;
        let a = g.analyse(&bad);
        assert_eq!(a.support[1].status, "unsupported", "b's own derivation");
        assert_eq!(a.support[2].status, "supported");
    }

    #[test]
    fn a_duplicate_is_counted_once_under_its_root() {
        let g = toy();
        let mut v = vec![Verdict::Verified; 6];
        v[0] = Verdict::Violated;
        v[4] = Verdict::Violated;
        let a = g.analyse(&v);
        assert_eq!(a.findings_total, 2);
        assert_eq!(a.root_findings.len(), 1, "{:?}", a.root_findings);
        assert_eq!(a.root_findings[0].id, "a");
        assert_eq!(a.root_findings[0].duplicates, vec!["e".to_string()]);
        // Without the declaration the two would be two roots.
        let plain = ProofGraph::build(
            &["a", "b", "c", "d", "e", "main"],
            &parse_table(&TOY.replace("same_finding_as = \"a\"", "")).unwrap(),
        );
        assert_eq!(plain.analyse(&v).root_findings.len(), 2);
    }

    #[test]
    fn the_duplicate_stands_in_for_a_root_that_is_not_a_finding() {
        let g = toy();
        let mut v = vec![Verdict::Verified; 6];
        v[4] = Verdict::Inconsistent;
        let a = g.analyse(&v);
        assert_eq!(a.root_findings.len(), 1);
        assert_eq!(a.root_findings[0].id, "e");
    }

    #[test]
    fn findings_on_the_path_to_the_main_result_rank_first() {
        let t = r#"
            ["x"]
            ["y"]
            uses = ["x"]
            ["z"]
            uses = ["y"]
            ["w"]
            uses = ["y"]
            ["q"]
            ["r"]
            uses = ["q"]
            ["Prop 6.1"]
            uses = ["r"]
        "#;
        // x has 3 downstream (y, z, w) but q breaks Prop 6.1 (downstream r, Prop 6.1).
        let g = ProofGraph::build(
            &["x", "y", "z", "w", "q", "r", "Prop 6.1"],
            &parse_table(t).unwrap(),
        );
        let mut v = vec![Verdict::HoldsOnSamples; 7];
        v[0] = Verdict::Violated;
        v[4] = Verdict::Unstated;
        let a = g.analyse(&v);
        assert_eq!(a.root_findings[0].id, "q");
        assert!(a.root_findings[0].breaks_main_result);
        assert_eq!(a.root_findings[1].id, "x");
        assert_eq!(a.root_findings[1].downstream_count, 3);
    }

    #[test]
    fn unknown_labels_and_cycles_are_detected() {
        let t =
            parse_table("[\"a\"]\nuses = [\"b\", \"nope\"]\n[\"b\"]\nuses = [\"a\"]\n").unwrap();
        let g = ProofGraph::build(&["a", "b"], &t);
        assert_eq!(g.unknown_labels.len(), 1);
        assert!(g.is_cyclic());
        assert!(!toy().is_cyclic());
    }
}
