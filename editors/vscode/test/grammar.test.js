// Tokenizes the fixtures under test/fixtures with the TextMate grammar (the same engine as
// VS Code: vscode-textmate + the Oniguruma WebAssembly build) and checks the scopes of chosen
// tokens. Run with `npm test` (node --test).
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const vsctm = require('vscode-textmate');
const oniguruma = require('vscode-oniguruma');

const ROOT = path.join(__dirname, '..');
const FIXTURES = path.join(__dirname, 'fixtures');
const GRAMMAR = path.join(ROOT, 'syntaxes', 'symo.tmLanguage.json');
const REPO = path.join(ROOT, '..', '..');

let grammarPromise;
function loadGrammar() {
  if (!grammarPromise) {
    const wasm = fs.readFileSync(require.resolve('vscode-oniguruma/release/onig.wasm'));
    const onigLib = oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength)).then(() => ({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }));
    const registry = new vsctm.Registry({
      onigLib,
      loadGrammar: async (scopeName) => {
        if (scopeName !== 'source.symo') return null;
        return vsctm.parseRawGrammar(fs.readFileSync(GRAMMAR, 'utf8'), GRAMMAR);
      },
    });
    grammarPromise = registry.loadGrammar('source.symo');
  }
  return grammarPromise;
}

/** Tokenizes a whole text: one array per line of { start, end, text, scopes }. */
async function tokenize(text) {
  const grammar = await loadGrammar();
  let state = vsctm.INITIAL;
  return text.split(/\r?\n/).map((line) => {
    const r = grammar.tokenizeLine(line, state);
    state = r.ruleStack;
    return r.tokens.map((t) => ({
      start: t.startIndex,
      end: Math.min(t.endIndex, line.length),
      text: line.slice(t.startIndex, t.endIndex),
      scopes: t.scopes,
    }));
  });
}

const cache = new Map();
function tokenizeFixture(name) {
  if (!cache.has(name)) cache.set(name, tokenize(fs.readFileSync(path.join(FIXTURES, name), 'utf8')));
  return cache.get(name);
}

// Data-driven table: [fixture, line (1-based), token text, expected scope substring, occurrence (1-based, default 1)].
// Every character of the n-th occurrence of the text on that line must carry a scope containing
// the expected substring. An expected string starting with '!' asserts the scope is absent.
const CASES = [
  // comments: line, block (multi-line), doc; keywords and non-ASCII text inside them stay comments
  ['tricky.symo', 1, 'Stäubli', 'comment.line.double-slash.symo'],
  ['tricky.symo', 1, 'robot', 'comment.line.double-slash.symo'],
  ['tricky.symo', 1, 'robot', '!storage.type'],
  ['tricky.symo', 1, '//', 'punctuation.definition.comment.symo'],
  ['tricky.symo', 2, '/*', 'punctuation.definition.comment.begin.symo'],
  ['tricky.symo', 3, 'joint', 'comment.block.symo'],
  ['tricky.symo', 3, '90', '!constant.numeric'],
  ['tricky.symo', 4, 'Stäubli', 'comment.block.symo'],
  ['tricky.symo', 4, 'kg·m²', 'comment.block.symo'],
  ['tricky.symo', 4, '*/', 'punctuation.definition.comment.end.symo'],
  ['tricky.symo', 5, 'A doc comment', 'comment.line.documentation.symo'],
  ['joints.symo', 16, 'Spherical joint', 'comment.line.documentation.symo'],
  ['joints.symo', 24, 'revolute', 'keyword.other.joint-kind.symo'],
  ['joints.symo', 24, 'placed by the use site', 'comment.line.double-slash.symo'],
  // use declarations
  ['tricky.symo', 6, 'use', 'keyword.control.import.symo'],
  ['tricky.symo', 6, 'std', 'entity.name.namespace.symo'],
  ['tricky.symo', 6, 'joints', 'entity.name.namespace.symo'],
  ['tricky.symo', 6, '::', 'punctuation.separator.namespace.symo'],
  ['tricky.symo', 6, '{', 'punctuation.section.braces.begin.symo'],
  ['tricky.symo', 6, 'spherical', 'entity.name.type.joint-type.symo'],
  ['tricky.symo', 6, 'universal', 'entity.name.type.joint-type.symo'],
  ['tricky.symo', 6, ';', 'punctuation.terminator.symo'],
  ['tricky.symo', 7, '*', 'keyword.operator.wildcard.symo'],
  ['tricky.symo', 8, 'lib', 'entity.name.namespace.symo'],
  ['tricky.symo', 8, 'parallel_jaw', 'entity.name.type.joint-type.symo'],
  ['tricky.symo', 8, '<project root>', 'comment.line.double-slash.symo'],
  ['rx90_tool.symo', 15, 'spherical', 'entity.name.type.joint-type.symo'],
  ['rx90_tool.symo', 4, 'spherical', 'comment.line.double-slash.symo'],
  ['rx90_tool.symo', 26, 'spherical', 'entity.name.type.joint-type.symo'],
  // robot
  ['tricky.symo', 10, 'robot', 'storage.type.robot.symo'],
  ['tricky.symo', 10, 'Tricky', 'entity.name.type.robot.symo'],
  ['tricky.symo', 10, '{', 'punctuation.section.block.begin.symo'],
  ['sr400.symo', 8, 'SR400', 'entity.name.type.robot.symo'],
  // gravity and numbers with units
  ['tricky.symo', 11, 'gravity', 'keyword.other.statement.symo'],
  ['tricky.symo', 11, '[', 'punctuation.section.brackets.begin.symo'],
  ['tricky.symo', 11, '-', 'keyword.operator.arithmetic.symo'],
  ['tricky.symo', 11, '9.81', 'constant.numeric.symo'],
  ['tricky.symo', 11, 'm/s^2', 'meta.unit.symo'],
  ['tricky.symo', 11, 'm', 'keyword.other.unit.symo'],
  ['tricky.symo', 11, 's', 'keyword.other.unit.symo'],
  ['tricky.symo', 11, '/', 'keyword.operator.unit.symo'],
  ['tricky.symo', 11, '2', 'constant.numeric.exponent.symo'],
  // param
  ['tricky.symo', 12, 'param', 'storage.type.param.symo'],
  ['tricky.symo', 12, 'D3', 'entity.name.variable.parameter.symo'],
  ['tricky.symo', 12, '=', 'keyword.operator.assignment.symo'],
  ['tricky.symo', 12, '0.45', 'constant.numeric.symo'],
  ['tricky.symo', 12, 'm', 'keyword.other.unit.symo'],
  ['tricky.symo', 13, 'L', 'entity.name.variable.parameter.symo'],
  ['tricky.symo', 13, '*', 'keyword.operator.arithmetic.symo'],
  ['tricky.symo', 13, 'D3', 'variable.other.symo'],
  ['tricky.symo', 13, '+', 'keyword.operator.arithmetic.symo'],
  ['tricky.symo', 13, 'mm', 'keyword.other.unit.symo'],
  ['tricky.symo', 14, '1.5e-3', 'constant.numeric.symo'],
  ['tricky.symo', 14, 'm', 'keyword.other.unit.symo'],
  ['tricky.symo', 15, '.5', 'constant.numeric.symo'],
  ['tricky.symo', 16, 'β', 'entity.name.variable.parameter.symo'],
  ['tricky.symo', 16, 'sqrt', 'support.function.math.symo'],
  ['tricky.symo', 16, '(', 'punctuation.section.parens.begin.symo'],
  ['tricky.symo', 16, ')', 'punctuation.section.parens.end.symo'],
  ['tricky.symo', 17, 'RL4', 'entity.name.variable.parameter.symo'],
  // joints: kinds, modifiers, antecedents, fields
  ['tricky.symo', 19, 'joint', 'storage.type.joint.symo'],
  ['tricky.symo', 19, 'j1', 'entity.name.variable.joint.symo'],
  ['tricky.symo', 19, 'revolute', 'keyword.other.joint-kind.symo'],
  ['tricky.symo', 19, 'elastic', 'storage.modifier.symo'],
  ['tricky.symo', 19, 'on', 'keyword.other.symo'],
  ['tricky.symo', 19, 'base', 'constant.language.base.symo'],
  ['tricky.symo', 19, 'k', 'variable.other.property.field.symo'],
  ['tricky.symo', 19, 'K1', 'variable.other.symo'],
  ['tricky.symo', 20, 'prismatic', 'keyword.other.joint-kind.symo'],
  ['tricky.symo', 20, 'passive', 'storage.modifier.symo'],
  ['tricky.symo', 20, 'j1', 'variable.other.joint.symo'],
  ['tricky.symo', 20, 'alpha', 'variable.other.property.field.symo'],
  ['tricky.symo', 20, '-', 'keyword.operator.arithmetic.symo'],
  ['tricky.symo', 20, '90', 'constant.numeric.symo'],
  ['tricky.symo', 20, 'deg', 'keyword.other.unit.symo'],
  ['tricky.symo', 20, 'theta', 'variable.other.property.field.symo'],
  ['tricky.symo', 20, 'pi', 'constant.language.pi.symo'],
  ['tricky.symo', 20, '}', 'punctuation.section.block.end.symo'],
  ['tricky.symo', 21, 'wrist', 'entity.name.variable.joint.symo'],
  ['tricky.symo', 21, 'spherical', 'entity.name.type.joint-type.symo'],
  ['tricky.symo', 21, 'r', 'variable.other.property.field.symo'],
  ['tricky.symo', 22, 'frame', 'storage.type.frame.symo'],
  ['tricky.symo', 22, 'tool', 'entity.name.variable.frame.symo'],
  ['tricky.symo', 22, 'wrist', 'variable.other.joint.symo'],
  ['tricky.symo', 22, '.', 'punctuation.accessor.dot.symo'],
  ['tricky.symo', 22, '2', 'variable.other.joint.element.symo'],
  ['tricky.symo', 22, ',', 'punctuation.separator.comma.symo'],
  ['tricky.symo', 22, 'gamma', 'variable.other.property.field.symo'],
  ['tricky.symo', 23, 'fixed', 'keyword.other.joint-kind.symo'],
  ['free_flyer.symo', 22, 'floating_base', 'entity.name.type.joint-type.symo'],
  ['free_flyer.symo', 22, 'vars', 'variable.other.property.field.symo'],
  ['free_flyer.symo', 22, 'theta_y', 'variable.other.symo'],
  ['highspeed2axis.symo', 27, 'elastic', 'storage.modifier.symo'],
  // loops
  ['tricky.symo', 25, 'loop', 'storage.type.loop.symo'],
  ['tricky.symo', 25, 'closing', 'entity.name.section.loop.symo'],
  ['tricky.symo', 26, 'cut', 'storage.type.cut.symo'],
  ['tricky.symo', 26, 'j9', 'entity.name.variable.joint.cut.symo'],
  ['tricky.symo', 26, 'between', 'keyword.other.symo'],
  ['tricky.symo', 26, 'j3', 'variable.other.joint.symo'],
  ['tricky.symo', 26, 'and', 'keyword.other.symo'],
  ['tricky.symo', 26, 'base', 'constant.language.base.symo'],
  ['tricky.symo', 27, 'closure', 'keyword.other.statement.symo'],
  ['sr400.symo', 24, 'parallelogram', 'entity.name.section.loop.symo'],
  ['sr400.symo', 25, 'j8', 'variable.other.joint.symo'],
  ['sr400.symo', 25, 'd9 = d3', 'comment.line.double-slash.symo'],
  // links, wrenches, base
  ['tricky.symo', 30, 'link', 'storage.type.link.symo'],
  ['tricky.symo', 30, 'j1', 'variable.other.link.symo'],
  ['tricky.symo', 30, 'general', 'constant.language.link-kind.symo'],
  ['tricky.symo', 31, 'massless', 'constant.language.link-kind.symo'],
  ['tricky.symo', 32, 'XX', 'variable.other.property.field.symo'],
  ['tricky.symo', 32, '0.056', 'constant.numeric.symo'],
  ['tricky.symo', 32, 'kg*m^2', 'meta.unit.symo'],
  ['tricky.symo', 32, 'kg', 'keyword.other.unit.symo'],
  ['tricky.symo', 32, '*', 'keyword.operator.unit.symo'],
  ['tricky.symo', 32, '^', 'keyword.operator.unit.symo'],
  ['tricky.symo', 32, 'M', 'variable.other.property.field.symo'],
  ['tricky.symo', 32, 'IA', 'variable.other.property.field.symo'],
  ['tricky.symo', 32, 'kg·m²', 'meta.unit.symo'],
  ['tricky.symo', 32, '·', 'keyword.operator.unit.symo'],
  ['tricky.symo', 32, '²', 'keyword.operator.unit.symo'],
  ['tricky.symo', 32, 'kg*m', 'meta.unit.symo', 2],
  ['tricky.symo', 33, 'mass', 'variable.other.property.field.symo'],
  ['tricky.symo', 33, 'inertia_com', 'variable.other.property.field.symo'],
  ['tricky.symo', 33, '0.005', 'constant.numeric.symo'],
  ['tricky.symo', 34, 'wrench', 'storage.type.link.symo'],
  ['tricky.symo', 34, 'j3', 'variable.other.link.symo'],
  ['tricky.symo', 34, 'FZ', 'variable.other.property.field.symo'],
  ['tricky.symo', 34, 'N', 'keyword.other.unit.symo'],
  ['tricky.symo', 34, 'N*m', 'meta.unit.symo'],
  ['tricky.symo', 35, 'base', 'keyword.other.statement.symo'],
  ['tricky.symo', 36, 'Z', 'variable.other.property.field.symo'],
  ['tricky.symo', 36, '[', 'punctuation.section.brackets.begin.symo', 2],
  ['tricky.symo', 36, ']', 'punctuation.section.brackets.end.symo'],
  ['tricky.symo', 36, ';', 'punctuation.terminator.symo'],
  ['tricky.symo', 39, 'base', 'keyword.other.statement.symo'],
  ['tricky.symo', 39, 'mobile', 'storage.modifier.symo'],
  ['tricky.symo', 40, 'N*m/rad', 'meta.unit.symo'],
  ['tricky.symo', 40, 'rad', 'keyword.other.unit.symo'],
  // a character that starts no token (E0001)
  ['tricky.symo', 41, '@', 'invalid.illegal.character.symo'],
  ['tricky.symo', 41, '3', 'constant.numeric.symo'],
  // unit names are only units right after a number
  ['joints.symo', 73, 'x', 'entity.name.variable.element.symo'],
  ['joints.symo', 73, 'theta', 'variable.other.property.field.symo'],
  ['rx90_tool.symo', 26, 'j4', 'entity.name.variable.joint.symo'],
];

test('grammar file is valid JSON with the scope name source.symo', () => {
  const g = JSON.parse(fs.readFileSync(GRAMMAR, 'utf8'));
  assert.equal(g.scopeName, 'source.symo');
});

test('table of expected scopes', async (t) => {
  let count = 0;
  for (const [fixture, lineNo, text, expected, occurrence = 1] of CASES) {
    const label = `${fixture}:${lineNo} ${JSON.stringify(text)}#${occurrence} ${expected}`;
    await t.test(label, async () => {
      const lines = await tokenizeFixture(fixture);
      const src = fs.readFileSync(path.join(FIXTURES, fixture), 'utf8').split(/\r?\n/)[lineNo - 1];
      assert.ok(src !== undefined, `line ${lineNo} does not exist`);
      let col = -1;
      for (let i = 0; i < occurrence; i++) {
        col = src.indexOf(text, col + 1);
        // Skip matches inside a longer word (`m` in `mm`): a whole-token match is wanted
        // unless the text is itself part of a comment phrase.
        while (col >= 0 && /^[\p{L}\p{Nd}_]/u.test(text) && (/[\p{L}\p{Nd}_]/u.test(src[col - 1] || '') || /[\p{L}\p{Nd}_]/u.test(src[col + text.length] || ''))) {
          col = src.indexOf(text, col + 1);
        }
        assert.ok(col >= 0, `${JSON.stringify(text)} (occurrence ${occurrence}) not found on line ${lineNo}: ${src}`);
      }
      const end = col + text.length;
      const negate = expected.startsWith('!');
      const want = negate ? expected.slice(1) : expected;
      for (const tok of lines[lineNo - 1]) {
        if (tok.end <= col || tok.start >= end) continue;
        const has = tok.scopes.some((s) => s.includes(want));
        assert.equal(
          has,
          !negate,
          `token ${JSON.stringify(tok.text)} at ${fixture}:${lineNo}:${tok.start + 1} has scopes ${tok.scopes.join(' ')}`
        );
      }
      count++;
    });
  }
  assert.equal(count, CASES.length);
});

test('fixtures, the standard library and the examples tokenize without invalid characters', async () => {
  const files = fs.readdirSync(FIXTURES).map((f) => path.join(FIXTURES, f));
  for (const dir of [path.join(REPO, 'std'), path.join(REPO, 'std', 'robots'), path.join(REPO, 'examples')]) {
    if (fs.existsSync(dir)) for (const f of fs.readdirSync(dir)) if (f.endsWith('.symo')) files.push(path.join(dir, f));
  }
  for (const file of files) {
    const lines = await tokenize(fs.readFileSync(file, 'utf8'));
    lines.forEach((toks, i) => {
      for (const tok of toks) {
        if (tok.scopes.some((s) => s.startsWith('invalid'))) {
          if (path.basename(file) === 'tricky.symo' && tok.text === '@') continue;
          assert.fail(`${file}:${i + 1}: invalid token ${JSON.stringify(tok.text)}`);
        }
      }
    });
  }
});

test('the symo code blocks of docs/language.md tokenize without invalid characters', async (t) => {
  const doc = path.join(REPO, 'docs', 'language.md');
  if (!fs.existsSync(doc)) return t.skip('docs/language.md not found');
  const blocks = [...fs.readFileSync(doc, 'utf8').matchAll(/```symo\n([\s\S]*?)```/g)].map((m) => m[1]);
  assert.ok(blocks.length > 5);
  for (const block of blocks) {
    const lines = await tokenize(block);
    lines.forEach((toks, i) => {
      for (const tok of toks) {
        assert.ok(!tok.scopes.some((s) => s.startsWith('invalid')), `docs block line ${i + 1}: ${JSON.stringify(tok.text)}`);
      }
    });
  }
});

test('every keyword of the lexer is highlighted as a keyword, never as a name', async (t) => {
  const lexer = path.join(REPO, 'compiler', 'syntax', 'src', 'lexer.rs');
  if (!fs.existsSync(lexer)) return t.skip('lexer.rs not found');
  const keywords = [...fs.readFileSync(lexer, 'utf8').matchAll(/#\[token\("([a-z_]+)"\)\]/g)].map((m) => m[1]);
  assert.ok(keywords.length >= 25, `found ${keywords.length} keywords`);
  for (const kw of keywords) {
    const [toks] = await tokenize(`${kw} `);
    const tok = toks.find((x) => x.text.trim() === kw);
    assert.ok(tok, kw);
    const scope = tok.scopes[tok.scopes.length - 1];
    assert.match(scope, /^(keyword|storage|constant\.language)\./, `${kw}: ${scope}`);
  }
});

test('every unit name of the parser is a unit after a number', async (t) => {
  const parser = path.join(REPO, 'compiler', 'syntax', 'src', 'parser.rs');
  if (!fs.existsSync(parser)) return t.skip('parser.rs not found');
  const m = fs.readFileSync(parser, 'utf8').match(/UNIT_NAMES: &\[&str\] = &\[([^\]]*)\]/);
  assert.ok(m, 'UNIT_NAMES not found');
  const units = [...m[1].matchAll(/"([^"]+)"/g)].map((x) => x[1]);
  assert.ok(units.length >= 9);
  for (const u of units) {
    for (const src of [`2 ${u}`, `2${u}`, `1.5e-3 ${u}^2`, `3 kg*${u}`]) {
      const [toks] = await tokenize(src);
      const tok = toks.find((x) => x.text === u);
      assert.ok(tok, `${src}: ${JSON.stringify(toks.map((x) => x.text))}`);
      assert.ok(tok.scopes.includes('keyword.other.unit.symo'), `${src}: ${tok.scopes.join(' ')}`);
    }
    // Not a unit when it does not follow a number.
    const [toks] = await tokenize(`d = ${u}`);
    const tok = toks.find((x) => x.text === u);
    assert.ok(!tok.scopes.includes('keyword.other.unit.symo'), `d = ${u}: ${tok.scopes.join(' ')}`);
  }
});

module.exports = { CASES };

test('language configuration and snippets are well-formed', () => {
  const conf = JSON.parse(fs.readFileSync(path.join(ROOT, 'language-configuration.json'), 'utf8'));
  assert.equal(conf.comments.lineComment, '//');
  assert.deepEqual(conf.comments.blockComment, ['/*', '*/']);
  new RegExp(conf.indentationRules.increaseIndentPattern);
  new RegExp(conf.indentationRules.decreaseIndentPattern);
  assert.ok(new RegExp(conf.indentationRules.increaseIndentPattern).test('robot RX90 {'));
  assert.ok(!new RegExp(conf.indentationRules.increaseIndentPattern).test('joint j2 revolute on j1 { alpha = 90 deg }'));
  assert.ok(new RegExp(conf.indentationRules.decreaseIndentPattern).test('    }'));
  assert.deepEqual('inertia_com = 0.5 kg·m² β3'.match(new RegExp(conf.wordPattern, 'g')), ['inertia_com', '0.5', 'kg', 'm', 'β3']);

  const snippets = JSON.parse(fs.readFileSync(path.join(ROOT, 'snippets', 'symo.json'), 'utf8'));
  const prefixes = Object.values(snippets).map((s) => s.prefix);
  for (const p of ['robot', 'joint', 'frame', 'link', 'loop', 'param', 'use']) assert.ok(prefixes.includes(p), p);
  for (const [name, s] of Object.entries(snippets)) {
    assert.ok(Array.isArray(s.body) && s.body.length > 0 && s.description, name);
  }

  const pkg = JSON.parse(fs.readFileSync(path.join(ROOT, 'package.json'), 'utf8'));
  assert.equal(pkg.contributes.grammars[0].scopeName, 'source.symo');
  assert.deepEqual(pkg.contributes.languages[0].extensions, ['.symo']);
  const props = pkg.contributes.configuration.properties;
  assert.equal(props['robotc.serverPath'].default, 'robotc');
  assert.deepEqual(props['robotc.serverArgs'].default, ['lsp']);
  assert.equal(props['robotc.outputDirectory'].default, 'gen');
  assert.ok(props['robotc.serverArgs'] && props['robotc.trace.server']);
});
