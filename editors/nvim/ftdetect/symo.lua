vim.filetype.add({ extension = { symo = 'symo' } })
