reeb_add_module(segmentation DEPENDS mesh geodesics morse reebgraph skeleton)
