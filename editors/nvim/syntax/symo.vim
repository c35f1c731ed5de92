" Vim syntax file for robotc .symo robot descriptions (keywords from compiler/syntax/src/lexer.rs).
if exists('b:current_syntax')
  finish
endif

syn iskeyword @,48-57,_,192-255

syn keyword symoInclude     use
syn keyword symoDeclaration robot joint_type joint frame link loop cut param wrench nextgroup=symoDeclName skipwhite
syn keyword symoStatement   closure gravity base
syn keyword symoKind        revolute prismatic fixed
syn keyword symoModifier    active passive elastic mobile
syn keyword symoLinkKind    general massless
syn keyword symoRelation    on between and
syn keyword symoConstant    pi
syn keyword symoFunction    sin cos tan sqrt
syn match   symoDeclName    "\h\w*" contained

" Numbers: 12, 0.45, .5, 1e-3, then an optional unit (m mm cm rad deg kg g s N, kg*m^2, kg·m², m/s^2).
syn match   symoNumber      "\<\d\+\(\.\d*\)\=\([eE][+-]\=\d\+\)\=" nextgroup=symoUnit skipwhite
syn match   symoNumber      "\.\d\+\([eE][+-]\=\d\+\)\=" nextgroup=symoUnit skipwhite
syn match   symoUnit        "\<\(mm\|cm\|m\|rad\|deg\|kg\|g\|s\|N\)\>\(\s*\^\s*\d\+\|²\)\=\(\s*[*·/]\s*\(mm\|cm\|m\|rad\|deg\|kg\|g\|s\|N\)\>\(\s*\^\s*\d\+\|²\)\=\)*" contained

syn match   symoField       "\<\h\w*\>\ze\s*=" 
syn match   symoPath        "\<\h\w*\ze::"
syn match   symoOperator    "[-+*/^·²=]"

syn keyword symoTodo        TODO FIXME XXX NOTE contained
syn match   symoDocComment  "///.*$" contains=symoTodo,@Spell
syn match   symoComment     "//\(/\)\@!.*$" contains=symoTodo,@Spell
syn region  symoComment     start="/\*" end="\*/" contains=symoTodo,@Spell
syn region  symoString      start=+"+ skip=+\\.+ end=+"+ oneline

hi def link symoInclude     Include
hi def link symoDeclaration Keyword
hi def link symoStatement   Statement
hi def link symoKind        Type
hi def link symoModifier    StorageClass
hi def link symoLinkKind    Constant
hi def link symoRelation    Keyword
hi def link symoConstant    Constant
hi def link symoFunction    Function
hi def link symoDeclName    Identifier
hi def link symoNumber      Number
hi def link symoUnit        Special
hi def link symoField       Identifier
hi def link symoPath        PreProc
hi def link symoOperator    Operator
hi def link symoTodo        Todo
hi def link symoDocComment  SpecialComment
hi def link symoComment     Comment
hi def link symoString      String

syn sync ccomment symoComment minlines=50

let b:current_syntax = 'symo'
