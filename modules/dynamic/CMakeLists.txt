reeb_add_module(dynamic DEPENDS skeleton reebgraph morse mesh)
