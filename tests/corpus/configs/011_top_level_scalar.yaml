# corpus: the top level is a plain string
just some text
