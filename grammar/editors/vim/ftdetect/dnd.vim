au BufRead,BufNewFile *.dnd set filetype=dnd
