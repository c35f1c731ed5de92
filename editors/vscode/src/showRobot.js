// The command "robotc: Show robot" (`robotc.showRobot`): runs `robotc draw` on the active .symo
// file (the robot under the cursor when the file declares several) and shows the SVG in a webview
// beside the editor, redrawn each time the file is saved. The drawing is of the file as saved:
// `robotc draw` reads it from disk.
//
// The functions above `register` know nothing of VS Code (the tests call them directly);
// `register` takes the `vscode` module and the process runner as arguments for the same reason.
'use strict';

const path = require('path');
const childProcess = require('child_process');

// `robot NAME` at the start of a line (robots are items of the file, never nested).
const ROBOT = /^[ \t]*robot[ \t]+([A-Za-z_][A-Za-z0-9_]*)/gm;

/** The robots a text declares, in order: { name, offset } (offset of the `robot` keyword line). */
function robots(text) {
  const out = [];
  for (const m of text.matchAll(ROBOT)) out.push({ name: m[1], offset: m.index });
  return out;
}

/**
 * The robot to draw for a cursor at `offset`: undefined when the file declares at most one (then
 * `robotc draw` takes the only one), else the last one declared before the cursor (the first one
 * when the cursor is above them all).
 */
function robotAt(text, offset) {
  const all = robots(text);
  if (all.length < 2) return undefined;
  let pick = all[0];
  for (const r of all) if (r.offset <= offset) pick = r;
  return pick.name;
}

/**
 * The program that runs `robotc draw`: `robotc.cliPath` when set, else `robotc.serverPath` when it
 * is started as `robotc lsp` (it is robotc itself), else `robotc` on PATH.
 */
function cliCommand(get) {
  const cli = get('cliPath');
  if (cli) return cli;
  const server = get('serverPath') || 'robotc';
  const args = get('serverArgs') || ['lsp'];
  return args.length === 1 && args[0] === 'lsp' ? server : 'robotc';
}

/** The arguments of `robotc draw` for a file, a robot (or undefined) and the settings. */
function drawArgs(file, robot, { view, values }) {
  const args = ['draw', file];
  if (robot) args.push('--robot', robot);
  args.push('--view', view || 'iso');
  if (values) args.push('--values', values);
  return args;
}

function escapeHtml(s) {
  return s.replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c]);
}

/** The webview's page: the SVG inline, no scripts (the content security policy allows none). */
function webviewHtml(svg, title) {
  return [
    '<!DOCTYPE html>',
    '<html lang="en"><head><meta charset="utf-8">',
    `<meta http-equiv="Content-Security-Policy" content="default-src 'none'; style-src 'unsafe-inline'; img-src data:;">`,
    `<title>${escapeHtml(title)}</title>`,
    '<style>body { background: #ffffff; margin: 0; padding: 8px; } svg { max-width: 100%; height: auto; }</style>',
    '</head><body>',
    svg,
    '</body></html>',
  ].join('\n');
}

/**
 * Runs `command args` in `cwd`: { svg, warnings } when it succeeds, { error } with robotc's own
 * message (standard error) when it does not.
 */
function runRobotc(command, args, cwd) {
  return new Promise((resolve) => {
    childProcess.execFile(command, args, { cwd, maxBuffer: 64 * 1024 * 1024 }, (err, stdout, stderr) => {
      const message = String(stderr || '').trim();
      if (err && err.code === 'ENOENT') {
        resolve({ error: `could not run '${command}': install robotc or set robotc.cliPath` });
      } else if (err) {
        resolve({ error: message || err.message });
      } else {
        resolve({ svg: String(stdout), warnings: message });
      }
    });
  });
}

/**
 * Registers `robotc.showRobot` and the redraw on save. `run` is the process runner (runRobotc).
 * @param {{ subscriptions: { dispose(): any }[] }} context
 * @param {typeof import('vscode')} vscode
 */
function register(context, vscode, run = runRobotc) {
  /** @type {any} */
  let panel;
  /** @type {{ uri: string, robot: string | undefined } | undefined} */
  let shown;

  async function draw(document, robot) {
    const config = vscode.workspace.getConfiguration('robotc');
    const get = (key) => config.get(key);
    const folder = vscode.workspace.getWorkspaceFolder(document.uri);
    const cwd = folder ? folder.uri.fsPath : path.dirname(document.uri.fsPath);
    const values = get('drawValues') ? path.resolve(cwd, get('drawValues')) : undefined;
    const args = drawArgs(document.uri.fsPath, robot, { view: get('drawView'), values });
    const result = await run(cliCommand(get), args, cwd);
    if (result.error) {
      vscode.window.showErrorMessage(`robotc: Show robot: ${result.error}`);
      return false;
    }
    if (result.warnings) vscode.window.showWarningMessage(`robotc: Show robot: ${result.warnings}`);
    const title = `Robot: ${robot || path.basename(document.uri.fsPath)}`;
    if (!panel) {
      panel = vscode.window.createWebviewPanel(
        'robotc.robot',
        title,
        { viewColumn: vscode.ViewColumn.Beside, preserveFocus: true },
        { enableScripts: false }
      );
      panel.onDidDispose(() => {
        panel = undefined;
        shown = undefined;
      });
    }
    panel.title = title;
    panel.webview.html = webviewHtml(result.svg, title);
    return true;
  }

  context.subscriptions.push(
    vscode.commands.registerCommand('robotc.showRobot', async () => {
      const editor = vscode.window.activeTextEditor;
      if (!editor || editor.document.languageId !== 'symo') {
        vscode.window.showErrorMessage('robotc: Show robot draws the robot of a .symo file: open one first.');
        return false;
      }
      const document = editor.document;
      const robot = robotAt(document.getText(), document.offsetAt(editor.selection.active));
      shown = { uri: document.uri.toString(), robot };
      return draw(document, robot);
    }),
    vscode.workspace.onDidSaveTextDocument((document) => {
      if (panel && shown && document.uri.toString() === shown.uri) return draw(document, shown.robot);
      return undefined;
    })
  );
}

module.exports = { robots, robotAt, cliCommand, drawArgs, webviewHtml, runRobotc, register };
