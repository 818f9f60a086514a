reeb_add_module(reebgraph DEPENDS mesh)
