# The off-screen renderer (OSMesa) arrives with the rendering issue; see render/README.md.
