from colornav.cli.main import app

app(prog_name="colornav")
