#!/usr/bin/env bash
# CI for the VS Code extension: install the pinned dev dependencies, run the grammar and Show robot
# tests, build the .vsix and check its contents. Run from anywhere: `bash editors/vscode/ci.sh`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

echo "== vscode extension: npm ci"
npm ci --no-audit --no-fund --loglevel=error

if command -v python3 > /dev/null; then python3 syntaxes/generate.py --check; fi

# The "Show robot" tests run the real `robotc draw` (test/show-robot.test.js): build it (the
# workspace's tests build the same binary later).
if command -v cargo > /dev/null; then
    echo "== vscode extension: cargo build -p robotc (for the Show robot tests)"
    (cd ../.. && cargo build --locked --quiet -p robotc)
    ROBOTC_BIN="$(cd ../.. && pwd)/target/debug/robotc"
    export ROBOTC_BIN
fi

echo "== vscode extension: npm test"
if ! npm test --silent > test.log 2>&1; then cat test.log; rm -f test.log; exit 1; fi
grep -E '^# (tests|pass|fail) ' test.log
rm -f test.log

echo "== vscode extension: npm run package"
rm -f robotc.vsix
npm run --silent package > package.log 2>&1 || { cat package.log; exit 1; }
tail -n 1 package.log
rm -f package.log

test -s robotc.vsix || { echo "robotc.vsix was not produced" >&2; exit 1; }
listing="$(unzip -Z1 robotc.vsix)"
for f in extension/package.json extension/out/extension.js extension/syntaxes/symo.tmLanguage.json \
         extension/language-configuration.json extension/snippets/symo.json; do
    grep -qx "$f" <<<"$listing" || { echo "robotc.vsix lacks $f" >&2; echo "$listing" >&2; exit 1; }
done
if grep -q '^extension/node_modules/' <<<"$listing"; then
    echo "robotc.vsix unexpectedly ships node_modules (the client is bundled)" >&2; exit 1
fi
node test/bundle-check.js
echo "== vscode extension: ok ($(wc -c < robotc.vsix) bytes, $(wc -l <<<"$listing") files)"
