-- Neovim support for robotc `.symo` files: filetype detection and the robotc language server.
--
--   require('robotc').setup({
--     cmd = { 'robotc', 'lsp' },           -- or { 'robotc-lsp' }, or a full path
--     output_directory = 'gen',           -- where the "generate" code lens writes the models
--   })
--
-- Neovim >= 0.11 uses vim.lsp.config / vim.lsp.enable; older versions need nvim-lspconfig.
local M = {}

M.defaults = {
  cmd = { 'robotc', 'lsp' },
  output_directory = 'gen',
  root_markers = { 'robotc.toml', '.git' },
}

--- Registers the `symo` filetype for `*.symo`.
function M.filetype()
  vim.filetype.add({ extension = { symo = 'symo' } })
end

local function config(opts)
  return {
    cmd = opts.cmd,
    filetypes = { 'symo' },
    root_markers = opts.root_markers,
    init_options = { outputDirectory = opts.output_directory },
  }
end

--- Sets up filetype detection and the language server.
function M.setup(opts)
  opts = vim.tbl_deep_extend('force', M.defaults, opts or {})
  M.filetype()

  if vim.lsp.config ~= nil and vim.lsp.enable ~= nil then
    -- Neovim >= 0.11: built-in configuration.
    vim.lsp.config('robotc', config(opts))
    vim.lsp.enable('robotc')
    return
  end

  -- Neovim < 0.11: nvim-lspconfig.
  local ok, lspconfig = pcall(require, 'lspconfig')
  if not ok then
    vim.notify('robotc: Neovim < 0.11 needs nvim-lspconfig for the language server', vim.log.levels.WARN)
    return
  end
  local configs = require('lspconfig.configs')
  local util = require('lspconfig.util')
  if not configs.robotc then
    configs.robotc = {
      default_config = {
        cmd = opts.cmd,
        filetypes = { 'symo' },
        root_dir = function(fname)
          return util.root_pattern(unpack(opts.root_markers))(fname) or vim.fs.dirname(fname)
        end,
        init_options = { outputDirectory = opts.output_directory },
        single_file_support = true,
      },
      docs = { description = 'robotc lsp: the robotc language server for .symo robot descriptions' },
    }
  end
  lspconfig.robotc.setup({})
end

return M
