reeb_add_module(segmentation DEPENDS mesh)
