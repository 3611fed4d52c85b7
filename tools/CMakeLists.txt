# tools: programs that generate media at build time
