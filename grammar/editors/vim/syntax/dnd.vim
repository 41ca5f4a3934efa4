" Vim syntax for DND, the Dyson network description language (grammar/dnd.ebnf).
if exists("b:current_syntax") | finish | endif
syn keyword dndDeclaration module system input output signal instance plant import const machine state initial entry rate fox inputs gate error
syn keyword dndConditional if then else when after
syn keyword dndOperator and or not
syn keyword dndConstant true false pi time
syn keyword dndType real bool int
syn keyword dndFunction integrate sin cos tan asin acos atan atan2 sinh cosh tanh exp log log10 sqrt abs floor ceil min max pow hypot sgn sign clamp wrap deg rad lookup sum dot norm rising falling edge hold since pulse pre gate der urdf
syn match dndNumber "\<\d\+\.\?\d*\([eE][+-]\?\d\+\)\?"
syn region dndString start=+"+ end=+"+ oneline
syn match dndComment "//.*$"
syn region dndComment start="/\*" end="\*/"
hi def link dndDeclaration Statement
hi def link dndConditional Conditional
hi def link dndOperator Operator
hi def link dndConstant Constant
hi def link dndType Type
hi def link dndFunction Function
hi def link dndNumber Number
hi def link dndString String
hi def link dndComment Comment
let b:current_syntax = "dnd"
