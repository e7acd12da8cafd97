"""The closed loop's algebraic loops as a master finds them from the model descriptions (fmpy's
reading of ModelStructure): with the connections of ssp/SystemStructure.ssd (plant q, qd to the
controller's q, qd; the controller's tau to the plant's tau), a master that orders the calls from
the declared dependencies (OMSimulator does, at initialization from InitialUnknowns and at
communication points from Outputs) must find no cycle. Without dependencies it would find one
through all nine torque/angle/velocity connections.
"""

from fmpy import read_model_description

from closed_loop_support import packaged  # noqa: F401  (fixture)

JOINTS = (1, 2, 3)
# (from FMU, output) -> (to FMU, input), as in the SSD.
CONNECTIONS = [(("plant", f"{b}[{i}]"), ("controller", f"{b}[{i}]")) for b in ("q", "qd") for i in JOINTS]
CONNECTIONS += [(("controller", f"tau[{i}]"), ("plant", f"tau[{i}]")) for i in JOINTS]


def graph(descriptions, which):
    """Edges known -> unknown inside each FMU (from `which` of ModelStructure) and along the
    connections; a missing dependencies attribute means every input."""
    edges = {}
    for fmu, md in descriptions.items():
        inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        # A dependency on a continuous state (the plant declares Model Exchange too) is no
        # algebraic one: the state is known at every communication point and event.
        states = {d.variable.derivative.name for d in md.derivatives}
        for u in getattr(md, which):
            deps = inputs if u.dependencies is None else [d.name for d in u.dependencies]
            deps = [d for d in deps if d not in states]
            for d in deps:
                edges.setdefault((fmu, d), set()).add((fmu, u.variable.name))
    for src, dst in CONNECTIONS:
        edges.setdefault(src, set()).add(dst)
    return edges


def cycle(edges):
    """A cycle of the directed graph, or None."""
    state = {}

    def visit(node, path):
        state[node] = 1
        for nxt in edges.get(node, ()):
            if state.get(nxt) == 1:
                return path[path.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt, path + [nxt])
                if found:
                    return found
        state[node] = 2
        return None

    for node in list(edges):
        if node not in state:
            found = visit(node, [node])
            if found:
                return found
    return None


def test_the_closed_loop_has_no_algebraic_loop(packaged):  # noqa: F811
    descriptions = {
        "plant": read_model_description(str(packaged["Puma560.fmu"])),
        "controller": read_model_description(str(packaged["Aftc.fmu"])),
    }
    for which in ("outputs", "initialUnknowns"):
        for md in descriptions.values():
            assert all(u.dependencies is not None for u in getattr(md, which)), which
        found = cycle(graph(descriptions, which))
        assert found is None, f"{which}: algebraic loop {found}"
    # The check can fail: with "depends on everything" the loop appears.
    for md in descriptions.values():
        for u in md.initialUnknowns:
            u.dependencies = None
    assert cycle(graph(descriptions, "initialUnknowns")) is not None
