// VS Code client for the robotc language server (`robotc lsp`, or `robotc-lsp`: LSP over stdio).
//
// Everything language-aware (diagnostics, hover, code lenses, commands, ...) lives in the server;
// this client only starts it. Code-lens commands such as "generate" are executed server-side:
// vscode-languageclient registers the server's executeCommandProvider commands itself and forwards
// them with workspace/executeCommand. The one client-side command, "robotc: Show robot", runs
// `robotc draw` (src/showRobot.js).
'use strict';

const vscode = require('vscode');
const { LanguageClient, TransportKind } = require('vscode-languageclient/node');
const showRobot = require('./showRobot');

/** @type {LanguageClient | undefined} */
let client;
/** @type {vscode.OutputChannel | undefined} */
let outputChannel;

// Settings whose change needs a new server process.
const RESTART_SETTINGS = ['robotc.serverPath', 'robotc.serverArgs', 'robotc.outputDirectory'];

function createClient() {
  const config = vscode.workspace.getConfiguration('robotc');
  const command = config.get('serverPath') || 'robotc';
  const args = config.get('serverArgs') || ['lsp'];
  const outputDirectory = config.get('outputDirectory') || 'gen';

  const executable = { command, args, transport: TransportKind.stdio };
  /** @type {import('vscode-languageclient/node').ServerOptions} */
  const serverOptions = { run: executable, debug: executable };

  /** @type {import('vscode-languageclient/node').LanguageClientOptions} */
  const clientOptions = {
    documentSelector: [{ language: 'symo' }],
    initializationOptions: { outputDirectory },
    outputChannel,
  };

  // The client id `robotc` makes vscode-languageclient honour the `robotc.trace.server` setting.
  return new LanguageClient('robotc', 'robotc language server', serverOptions, clientOptions);
}

async function startClient() {
  client = createClient();
  try {
    await client.start();
  } catch (err) {
    const path = vscode.workspace.getConfiguration('robotc').get('serverPath');
    vscode.window.showErrorMessage(
      `robotc: could not start the language server '${path}' (${err && err.message ? err.message : err}). ` +
        'Install it with `cargo install --locked --path compiler/robotc` (from the robotc repository) or set `robotc.serverPath`.'
    );
  }
}

async function stopClient() {
  if (!client) return;
  const old = client;
  client = undefined;
  try {
    await old.stop();
  } catch (_) {
    // The server may never have started (wrong path): nothing to stop.
  }
}

/** @param {vscode.ExtensionContext} context */
async function activate(context) {
  outputChannel = vscode.window.createOutputChannel('robotc');
  context.subscriptions.push(outputChannel);

  context.subscriptions.push(
    vscode.workspace.onDidChangeConfiguration(async (event) => {
      if (RESTART_SETTINGS.some((s) => event.affectsConfiguration(s))) {
        await stopClient();
        await startClient();
      }
    })
  );

  showRobot.register(context, vscode);

  await startClient();
}

function deactivate() {
  return stopClient();
}

module.exports = { activate, deactivate };
