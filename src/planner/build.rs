//! Turning a search result into a plan file and a DOT graph.

use std::fmt::Write;

use super::search::{Node, SearchResult};
use super::task::Task;
use crate::io::SceneSpec;
use crate::plan::{Plan, PlanStatus, StepList, clean_scene};
use crate::states::FingerPlacement;

/// The plan of a search result (`no_plan` with no steps when the search failed).
pub fn build_plan(task: &Task, result: &SearchResult, seconds: f64) -> crate::error::Result<Plan> {
    let mut path: Vec<&Node> = Vec::new();
    let mut cur = result.goal;
    while let Some(i) = cur {
        path.push(&result.nodes[i]);
        cur = result.nodes[i].parent;
    }
    path.reverse();
    let mut steps = StepList::new();
    for node in &path {
        let fingers: Vec<FingerPlacement> = node
            .state
            .fingers
            .iter()
            .flatten()
            .map(|&i| task.candidates[i].clone())
            .collect();
        for (inst, choice) in node.instants.iter().zip(&node.choices) {
            let scene = inst.scene(&task.object, &fingers, &task.params)?;
            let best = (
                choice.modes.clone(),
                choice.forces.clone(),
                choice.stability,
            );
            steps.push(
                inst,
                &fingers,
                clean_scene(SceneSpec::from(&scene)),
                Some(best),
            );
        }
    }
    let (status, cost) = match result.goal {
        Some(g) => (PlanStatus::Found, result.nodes[g].g),
        None => (PlanStatus::NoPlan, 0.0),
    };
    Ok(steps.into_plan(
        &task.name,
        status,
        &task.object,
        cost,
        result.stats.expanded,
        result.stats.lp_solves,
        seconds,
    ))
}

/// The explored contact-state graph in Graphviz DOT (checked states and the motions between them; the
/// plan's path in bold).
pub fn to_dot(task: &Task, result: &SearchResult) -> String {
    let mut g = petgraph::graph::DiGraph::<String, String>::new();
    let ids: Vec<_> = result
        .nodes
        .iter()
        .map(|n| {
            let s = &n.state;
            let modes = s
                .modes
                .as_deref()
                .map_or("-".to_string(), crate::modes::mode_string);
            let label = if n.terminal {
                format!("goal\\ncost {:.3}", n.g)
            } else {
                format!(
                    "face {} ({:.2}, {:.2}) yaw {:.0}\\nfingers {:?} {}\\ng {:.3}",
                    s.face,
                    s.pos[0],
                    s.pos[1],
                    s.yaw.to_degrees(),
                    s.fingers.as_deref().unwrap_or(&[]),
                    modes,
                    n.g
                )
            };
            g.add_node(label)
        })
        .collect();
    for (i, n) in result.nodes.iter().enumerate() {
        if let (Some(p), Some(t)) = (n.parent, &n.transition) {
            g.add_edge(ids[p], ids[i], t.name().to_string());
        }
    }
    let mut on_path = vec![false; result.nodes.len()];
    let mut cur = result.goal;
    while let Some(i) = cur {
        on_path[i] = true;
        cur = result.nodes[i].parent;
    }
    let mut out = String::new();
    let _ = writeln!(out, "digraph \"{}\" {{", task.name.replace('"', "'"));
    let _ = writeln!(out, "  node [shape=box, fontsize=10];");
    for (i, idx) in ids.iter().enumerate() {
        let style = if on_path[i] {
            ", style=bold, color=blue"
        } else {
            ""
        };
        let _ = writeln!(out, "  n{} [label=\"{}\"{}];", idx.index(), g[*idx], style);
    }
    for e in g.edge_indices() {
        let (a, b) = g.edge_endpoints(e).expect("edge");
        let style = if on_path[a.index()] && on_path[b.index()] {
            ", style=bold, color=blue"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "  n{} -> n{} [label=\"{}\"{}];",
            a.index(),
            b.index(),
            g[e],
            style
        );
    }
    out.push_str("}\n");
    out
}
