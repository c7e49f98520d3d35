"""Compose an axis/constant LunarLander tree with its mirror image (x, vx, angle, angvel negated, legs and side engines swapped)."""
import copy, json, sys
NEG = {0, 2, 4, 5}
SWAP_F = {6: 7, 7: 6}

def mirror(node):
    n = copy.deepcopy(node)
    if n["function"] == "constant":
        w = n["weights"]; n["weights"] = [w[0], w[3], w[2], w[1]]
        return n
    f = n["feature"]; t = n["weights"][0]
    L, R = mirror(node["left"]), mirror(node["right"])
    if f in NEG:
        n["weights"] = [-t]; n["left"], n["right"] = R, L
    else:
        n["feature"] = SWAP_F.get(f, f); n["left"], n["right"] = L, R
    return n

def compose(tree, feature, original_on_ge):
    m = mirror(tree)
    root = {"function": "axis", "inputs": 8, "outputs": 1, "feature": feature, "weights": [0.0], "learnable": True, "activations": 0}
    root["left"], root["right"] = (tree, m) if original_on_ge else (m, tree)
    return root

if __name__ == "__main__":
    d = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    for f in (0, 2, 4, 5):
        for ge in (True, False):
            e = copy.deepcopy(d); e["tree"] = compose(d["tree"], f, ge)
            json.dump(e, open(f"{out}/mir_f{f}_{'orig_ge' if ge else 'orig_lt'}.json", "w"))
    e = copy.deepcopy(d); e["tree"] = mirror(d["tree"]); json.dump(e, open(f"{out}/mirrored.json", "w"))
