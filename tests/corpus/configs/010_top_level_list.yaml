# corpus: the top level is a list
- problem: {name: qtt}
- algorithm: {name: nsga2}
