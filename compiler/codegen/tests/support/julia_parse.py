# Parses Julia files with tree-sitter's Julia grammar (PyPI tree-sitter-julia) and fails on any
# ERROR or MISSING node; first checks that the parser rejects broken.jl (a file the caller writes
# with a syntax error), so the check can fail. Used by the codegen tests (emit.rs, igm.rs).
import sys, tree_sitter as ts, tree_sitter_julia as tj
parser = ts.Parser(ts.Language(tj.language()))
def errors(path):
    tree = parser.parse(open(path, "rb").read())
    out, stack = [], [tree.root_node]
    while stack:
        n = stack.pop()
        if n.is_error or n.is_missing:
            out.append(f"{path}:{n.start_point[0] + 1}:{n.start_point[1] + 1}: {n.type}")
        stack.extend(n.children)
    return out
assert errors("broken.jl"), "the parser accepted a broken file"
bad = [e for p in sys.argv[1:] for e in errors(p)]
print("\n".join(bad))
sys.exit(1 if bad else 0)
