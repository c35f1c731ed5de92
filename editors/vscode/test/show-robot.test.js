// "robotc: Show robot" (src/showRobot.js): the pure parts (which robot, which arguments, the
// webview page), and the command end to end with a stand-in for the `vscode` module that records
// what the extension does (panels, messages) and the real `robotc draw`: the command draws the
// active file beside the editor, a save redraws it, and robotc's errors become error messages.
// robotc is ROBOTC_BIN, else target/debug/robotc of the repository (ci.sh builds it); under CI
// a missing robotc fails the test instead of skipping it.
'use strict';

const test = require('node:test');
const assert = require('node:assert/strict');
const fs = require('node:fs');
const path = require('node:path');
const show = require('../src/showRobot');

const ROOT = path.join(__dirname, '..');
const REPO = path.join(ROOT, '..', '..');
const PACKAGE = JSON.parse(fs.readFileSync(path.join(ROOT, 'package.json'), 'utf8'));

test('the robot under the cursor is the last one declared before it', () => {
  const text = 'robot A {\n  joint j1 revolute on base\n}\n// robot C in a comment\nrobot B {\n}\n';
  assert.deepEqual(show.robots(text).map((r) => r.name), ['A', 'B']);
  assert.equal(show.robotAt(text, 0), 'A');
  assert.equal(show.robotAt(text, text.indexOf('j1')), 'A');
  assert.equal(show.robotAt(text, text.indexOf('robot B') + 3), 'B');
  assert.equal(show.robotAt(text, text.length), 'B');
  // one robot: robotc takes it, no --robot
  const one = fs.readFileSync(path.join(__dirname, 'fixtures', 'sr400.symo'), 'utf8');
  assert.equal(show.robotAt(one, one.length), undefined);
});

test('the arguments of robotc draw follow the settings', () => {
  assert.deepEqual(show.drawArgs('/w/r.symo', undefined, {}), ['draw', '/w/r.symo', '--view', 'iso']);
  assert.deepEqual(show.drawArgs('/w/r.symo', 'B', { view: 'top', values: '/w/v.json' }), [
    'draw', '/w/r.symo', '--robot', 'B', '--view', 'top', '--values', '/w/v.json',
  ]);
  const settings = (s) => (key) => s[key];
  assert.equal(show.cliCommand(settings({ cliPath: '/opt/robotc' })), '/opt/robotc');
  assert.equal(show.cliCommand(settings({ serverPath: '/bin/robotc', serverArgs: ['lsp'] })), '/bin/robotc');
  assert.equal(show.cliCommand(settings({ serverPath: 'robotc-lsp', serverArgs: [] })), 'robotc');
  assert.equal(show.cliCommand(settings({})), 'robotc');
});

test('the webview page holds the SVG and allows no script', () => {
  const html = show.webviewHtml('<svg xmlns="http://www.w3.org/2000/svg"></svg>', 'Robot: <A&B>');
  assert.match(html, /<svg xmlns/);
  assert.match(html, /Content-Security-Policy" content="default-src 'none';/);
  assert.doesNotMatch(html, /script-src/);
  assert.match(html, /<title>Robot: &lt;A&amp;B&gt;<\/title>/);
});

test('package.json contributes the command to the palette and the editor title of .symo files', () => {
  const command = PACKAGE.contributes.commands.find((c) => c.command === 'robotc.showRobot');
  assert.equal(`${command.category}: ${command.title}`, 'robotc: Show robot');
  assert.ok(PACKAGE.contributes.menus.commandPalette.some((m) => m.command === command.command && /symo/.test(m.when)));
  assert.ok(PACKAGE.contributes.menus['editor/title'].some((m) => m.command === command.command && /\.symo/.test(m.when)));
  const view = PACKAGE.contributes.configuration.properties['robotc.drawView'];
  assert.deepEqual(view.enum, ['iso', 'front', 'side', 'top']);
  // the extension registers what package.json contributes
  const source = fs.readFileSync(path.join(ROOT, 'src', 'showRobot.js'), 'utf8');
  assert.ok(source.includes(`registerCommand('${command.command}'`));
});

/** A stand-in for the `vscode` module: one editor, recorded panels and messages. */
function fakeVscode(file, offset, settings) {
  const text = fs.readFileSync(file, 'utf8');
  const uri = { fsPath: file, toString: () => `file://${file}` };
  const document = { uri, languageId: 'symo', getText: () => text, offsetAt: () => offset };
  const record = { commands: new Map(), saves: [], panels: [], errors: [], warnings: [] };
  const vscode = {
    ViewColumn: { Beside: -2 },
    window: {
      activeTextEditor: { document, selection: { active: {} } },
      showErrorMessage: (m) => record.errors.push(m),
      showWarningMessage: (m) => record.warnings.push(m),
      createWebviewPanel: (type, title, show, options) => {
        const panel = { type, title, show, options, webview: { html: '' }, disposers: [] };
        panel.onDidDispose = (f) => panel.disposers.push(f);
        record.panels.push(panel);
        return panel;
      },
    },
    commands: { registerCommand: (name, f) => record.commands.set(name, f) },
    workspace: {
      getConfiguration: () => ({ get: (key) => settings[key] }),
      getWorkspaceFolder: () => ({ uri: { fsPath: REPO } }),
      onDidSaveTextDocument: (f) => record.saves.push(f),
    },
  };
  return { vscode, record, document };
}

function robotcBinary() {
  const bin = process.env.ROBOTC_BIN || path.join(REPO, 'target', 'debug', 'robotc');
  return fs.existsSync(bin) ? bin : undefined;
}

const bin = robotcBinary();
const skip = !bin && !process.env.CI ? 'robotc is not built (cargo build --locked -p robotc)' : false;

test('Show robot draws the active file beside the editor and redraws it on save', { skip }, async () => {
  assert.ok(bin, 'robotc must be built for this test under CI (ci.sh builds it)');
  const file = path.join(REPO, 'std', 'robots', 'rx90.symo');
  const { vscode, record, document } = fakeVscode(file, 0, { cliPath: bin, drawView: 'front' });
  const context = { subscriptions: [] };
  show.register(context, vscode);
  assert.equal(context.subscriptions.length, 2, 'the command and the save listener are disposed with the extension');
  assert.equal(await record.commands.get('robotc.showRobot')(), true, record.errors.join('\n'));
  assert.equal(record.panels.length, 1);
  const panel = record.panels[0];
  assert.equal(panel.show.viewColumn, vscode.ViewColumn.Beside);
  assert.equal(panel.options.enableScripts, false);
  assert.match(panel.webview.html, /<svg [^>]*data-robot="RX90" data-view="front"/);
  assert.equal(panel.title, 'Robot: rx90.symo');
  // a save of the file redraws it, in the same panel
  panel.webview.html = '';
  await Promise.all(record.saves.map((f) => f(document)));
  assert.equal(record.panels.length, 1);
  assert.match(panel.webview.html, /data-robot="RX90"/);
  // a save of another file does not
  panel.webview.html = '';
  await Promise.all(record.saves.map((f) => f({ ...document, uri: { fsPath: '/x.symo', toString: () => 'file:///x.symo' } })));
  assert.equal(panel.webview.html, '');
  // closed, the panel is not redrawn on save
  panel.disposers.forEach((f) => f());
  await Promise.all(record.saves.map((f) => f(document)));
  assert.equal(panel.webview.html, '');
  assert.deepEqual(record.errors, []);
});

test('Show robot shows robotc errors as messages and reads drawValues', { skip }, async () => {
  assert.ok(bin, 'robotc must be built for this test under CI (ci.sh builds it)');
  const file = path.join(REPO, 'std', 'robots', 'sr400.symo');
  // the SR400's lengths are symbolic: without values robotc refuses, and says which
  let { vscode, record } = fakeVscode(file, 0, { cliPath: bin });
  show.register({ subscriptions: [] }, vscode);
  assert.equal(await record.commands.get('robotc.showRobot')(), false);
  assert.equal(record.panels.length, 0);
  assert.equal(record.errors.length, 1);
  assert.match(record.errors[0], /^robotc: Show robot: .*`d2`, `d3`, `d4`, `RL4`, `d8` have no value/s);
  // with the values of the documentation's image it draws, the loop closed
  ({ vscode, record } = fakeVscode(file, 0, { cliPath: bin, drawValues: 'docs/img/sr400-values.json' }));
  show.register({ subscriptions: [] }, vscode);
  assert.equal(await record.commands.get('robotc.showRobot')(), true, record.errors.join('\n'));
  assert.match(record.panels[0].webview.html, /data-robot="SR400"/);
  assert.match(record.panels[0].webview.html, /loop parallelogram: 9 \/ 10/);
  // a robotc that cannot be run
  ({ vscode, record } = fakeVscode(file, 0, { cliPath: path.join(REPO, 'no-such-robotc') }));
  show.register({ subscriptions: [] }, vscode);
  assert.equal(await record.commands.get('robotc.showRobot')(), false);
  assert.match(record.errors[0], /could not run .*no-such-robotc.*robotc\.cliPath/);
});

test('Show robot needs a .symo editor', async () => {
  const { vscode, record } = fakeVscode(path.join(__dirname, 'fixtures', 'sr400.symo'), 0, {});
  vscode.window.activeTextEditor.document.languageId = 'markdown';
  show.register({ subscriptions: [] }, vscode);
  assert.equal(await record.commands.get('robotc.showRobot')(), false);
  assert.match(record.errors[0], /open one first/);
});
