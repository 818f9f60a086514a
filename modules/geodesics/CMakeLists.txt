reeb_add_module(geodesics DEPENDS mesh)
