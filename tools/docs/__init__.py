"""The documentation site's build: its MkDocs hooks and the pages they generate."""
